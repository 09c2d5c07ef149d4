/* r_gl: shader programs and GL error reporting (see r_gl.h). */
#include "render/r_gl.h"

#include "assets/assets.h"

#include <stdio.h>

static int r_gl_compile(GLenum kind, const char *name, GLuint *shader, Err *e)
{
    char path[96];
    snprintf(path, sizeof path, "shaders/%s", name);
    size_t len = 0;
    const char *text = asset_find(path, &len);
    if (!text)
        return err_set(e, ERR_NOTFOUND, "data/%s is not compiled in", path);
    GLuint s = glCreateShader(kind);
    const GLchar *src = text;
    GLint n = (GLint)len;
    glShaderSource(s, 1, &src, &n);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[400] = "";
        GLsizei got = 0;
        glGetShaderInfoLog(s, (GLsizei)sizeof log, &got, log);
        glDeleteShader(s);
        return err_set(e, ERR_INTERNAL, "data/%s does not compile: %s", path, log);
    }
    *shader = s;
    return ERR_OK;
}

int r_gl_program(const char *vs, const char *fs, const char *const *tf_varyings, int tf_count,
                 GLuint *program, Err *e)
{
    *program = 0;
    GLuint v = 0, f = 0;
    int rc = r_gl_compile(GL_VERTEX_SHADER, vs, &v, e);
    if (rc)
        return rc;
    if ((rc = r_gl_compile(GL_FRAGMENT_SHADER, fs, &f, e))) {
        glDeleteShader(v);
        return rc;
    }
    GLuint p = glCreateProgram();
    glAttachShader(p, v);
    glAttachShader(p, f);
    if (tf_count > 0)
        glTransformFeedbackVaryings(p, tf_count, tf_varyings, GL_SEPARATE_ATTRIBS);
    glLinkProgram(p);
    glDeleteShader(v);
    glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[400] = "";
        GLsizei got = 0;
        glGetProgramInfoLog(p, (GLsizei)sizeof log, &got, log);
        glDeleteProgram(p);
        return err_set(e, ERR_INTERNAL, "shaders %s + %s do not link: %s", vs, fs, log);
    }
    *program = p;
    return ERR_OK;
}

int r_gl_bind_block(GLuint program, const char *name, GLuint binding, Err *e)
{
    GLuint index = glGetUniformBlockIndex(program, name);
    if (index == GL_INVALID_INDEX)
        return err_set(e, ERR_NOTFOUND, "the shader has no uniform block %s", name);
    glUniformBlockBinding(program, index, binding);
    return ERR_OK;
}

static const char *r_gl_error_name(GLenum code)
{
    switch (code) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "an unknown GL error";
    }
}

int r_gl_check(const char *what, Err *e)
{
    GLenum first = glGetError();
    if (first == GL_NO_ERROR)
        return ERR_OK;
    /* Drain the rest so the next check starts clean (bounded: a lost context
     * may report forever). */
    for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; i++)
        ;
    return err_set(e, ERR_INTERNAL, "%s: %s", what, r_gl_error_name(first));
}
