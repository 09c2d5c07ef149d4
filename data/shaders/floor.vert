// floor.vert: one large square on the floor (y = 0), u_half_m metres from the
// origin each way; the grid is drawn per pixel in floor.frag.
#version 330 core

layout(location = 0) in vec2 a_corner; // -1 or 1 each

uniform mat4 u_view_proj;
uniform float u_half_m;

out vec3 v_position;

void main()
{
    v_position = vec3(a_corner.x * u_half_m, 0.0, a_corner.y * u_half_m);
    gl_Position = u_view_proj * vec4(v_position, 1.0);
}
