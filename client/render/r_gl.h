/* r_gl: the small layer over OpenGL 3.3 core the renderer is built on:
 * programs from the embedded shaders (compile and link errors become Err
 * messages naming the file and the driver's log), and GL errors as text.
 * Needs a current context (win). GL objects are plain handles; whoever
 * creates one deletes it.
 */
#ifndef FIGHT_R_GL_H
#define FIGHT_R_GL_H

#include "base/err.h"

#include <epoxy/gl.h>

/* Compiles and links data/shaders/VS and FS (names under shaders/, e.g.
 * "arm.vert"). tf_varyings, when tf_count > 0, are captured by transform
 * feedback (GL_SEPARATE_ATTRIBS), set before linking. *program is 0 on failure. */
int r_gl_program(const char *vs, const char *fs, const char *const *tf_varyings, int tf_count,
                 GLuint *program, Err *e);

/* Binds a program's uniform block called name to binding point; ERR_NOTFOUND
 * if the program has no such block. */
int r_gl_bind_block(GLuint program, const char *name, GLuint binding, Err *e);

/* ERR_INTERNAL with "what: GL_INVALID_OPERATION" (and so on) if glGetError
 * reports anything; clears every pending error. */
int r_gl_check(const char *what, Err *e);

#endif
