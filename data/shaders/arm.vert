// arm.vert: GPU skinning of the arm mesh, from the same vertex streams and
// palettes as common/skin.h's CPU kernels (positions, normals, u8 joints,
// unorm16 weights; a mat4 palette and its dual quaternions). Every lit mesh of
// the scene goes through here; u_skinning picks how a vertex is carried:
//   0  u_model only (the column's figure 2: a rigid segment, the dummy's body)
//   1  rigid: palette[joints[0]] (figure 3)
//   2  linear blend (figure 4)
//   3  dual quaternion
// v_position and v_normal are in world space (fighter space times u_model)
// and are also what transform feedback reads back to compare with the CPU.
#version 330 core

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uvec4 a_joints;
layout(location = 3) in vec4 a_weights;

layout(std140) uniform SkinPalette { mat4 u_skin[64]; };
layout(std140) uniform SkinPaletteDq { vec4 u_skin_dq[2 * 64]; };

uniform int u_skinning;
uniform mat4 u_model;
uniform mat4 u_view_proj;
uniform int u_heat_joint; // the joint whose weight v_heat carries, or -1

out vec3 v_position;
out vec3 v_normal;
out float v_heat;

vec3 quat_rotate(vec4 q, vec3 v)
{
    vec3 t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

void main()
{
    vec3 p = a_position;
    vec3 n = a_normal;
    if (u_skinning == 1) {
        mat4 m = u_skin[a_joints.x];
        p = (m * vec4(p, 1.0)).xyz;
        n = mat3(m) * n;
    } else if (u_skinning == 2) {
        mat4 m = u_skin[a_joints.x] * a_weights.x + u_skin[a_joints.y] * a_weights.y +
                 u_skin[a_joints.z] * a_weights.z + u_skin[a_joints.w] * a_weights.w;
        p = (m * vec4(p, 1.0)).xyz;
        n = mat3(m) * n;
    } else if (u_skinning == 3) {
        // Each influence is brought into the first one's hemisphere (q and -q
        // are one transform), the blend normalised by its real part's length.
        vec4 first = u_skin_dq[2u * a_joints.x];
        vec4 real = vec4(0.0), dual = vec4(0.0);
        for (int k = 0; k < 4; k++) {
            uint j = a_joints[k];
            vec4 r = u_skin_dq[2u * j], d = u_skin_dq[2u * j + 1u];
            float w = dot(first, r) < 0.0 ? -a_weights[k] : a_weights[k];
            real += w * r;
            dual += w * d;
        }
        float inv = 1.0 / max(length(real), 1e-30);
        real *= inv;
        dual *= inv;
        // translation = 2 * dual * conjugate(real)
        vec3 t = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
        p = quat_rotate(real, p) + t;
        n = quat_rotate(real, n);
    }
    vec4 world = u_model * vec4(p, 1.0);
    v_position = world.xyz;
    v_normal = normalize(mat3(u_model) * n);
    float heat = 0.0;
    for (int k = 0; k < 4; k++)
        heat += int(a_joints[k]) == u_heat_joint ? a_weights[k] : 0.0;
    v_heat = heat;
    gl_Position = u_view_proj * world;
}
