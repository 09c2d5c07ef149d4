// floor.frag: a grid of 25 cm squares with a line every metre, antialiased
// with the screen-space derivative, fading with distance so the horizon stays
// calm (and the pictures made of it compress). The fighters' line (x = 0) is drawn brighter.
#version 330 core

in vec3 v_position;

uniform vec3 u_eye;

out vec4 frag_color;

float grid_line(vec2 p, float spacing, float width_px)
{
    vec2 q = p / spacing;
    vec2 d = fwidth(q);
    vec2 g = abs(fract(q - 0.5) - 0.5) / max(d, vec2(1e-6));
    return 1.0 - clamp(min(g.x, g.y) / width_px, 0.0, 1.0);
}

void main()
{
    vec2 p = v_position.xz;
    float minor = grid_line(p, 0.25, 1.0);
    float major = grid_line(p, 1.0, 1.5);
    float axis_w = fwidth(p.x);
    float axis = 1.0 - clamp(abs(p.x) / max(axis_w * 1.5, 1e-6), 0.0, 1.0);
    vec3 c = vec3(0.30, 0.31, 0.33);
    c = mix(c, vec3(0.36, 0.37, 0.40), minor * 0.7);
    c = mix(c, vec3(0.46, 0.47, 0.51), major);
    c = mix(c, vec3(0.62, 0.50, 0.32), axis);
    float fade = clamp((length(v_position - u_eye) - 2.5) / 5.5, 0.0, 1.0);
    c = mix(c, vec3(0.24, 0.25, 0.28), fade);
    frag_color = vec4(c, 1.0);
}
