// lit.frag: the shading of every solid in the scene: a key light, a sky/ground
// ambient and a little specular, so the arm's shape reads at a glance. u_shade
// picks the colour: 0 u_color, 1 u_color tinted by v_heat toward u_tint (the
// selected bone), 2 the weight heat map of v_heat (blue 0, green, yellow, red 1).
#version 330 core

in vec3 v_position;
in vec3 v_normal;
in float v_heat;

uniform vec4 u_color;
uniform vec3 u_tint;
uniform int u_shade;
uniform vec3 u_eye;

out vec4 frag_color;

const vec3 LIGHT_DIR = vec3(0.40, 0.80, 0.45); // toward the light, normalised below
const vec3 SKY = vec3(0.42, 0.46, 0.55);
const vec3 GROUND = vec3(0.22, 0.20, 0.18);

vec3 heat_ramp(float h)
{
    h = clamp(h, 0.0, 1.0);
    vec3 c0 = vec3(0.10, 0.20, 0.90), c1 = vec3(0.10, 0.85, 0.35);
    vec3 c2 = vec3(0.95, 0.90, 0.15), c3 = vec3(0.90, 0.15, 0.10);
    if (h < 1.0 / 3.0)
        return mix(c0, c1, h * 3.0);
    if (h < 2.0 / 3.0)
        return mix(c1, c2, h * 3.0 - 1.0);
    return mix(c2, c3, h * 3.0 - 2.0);
}

void main()
{
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye - v_position);
    if (dot(n, v) < 0.0)
        n = -n; // the inside of an open cap, seen through a ghost
    vec3 l = normalize(LIGHT_DIR);
    vec3 base = u_color.rgb;
    if (u_shade == 1)
        base = mix(base, u_tint, clamp(v_heat, 0.0, 1.0) * 0.65);
    else if (u_shade == 2)
        base = heat_ramp(v_heat);
    float diffuse = max(dot(n, l), 0.0);
    vec3 ambient = mix(GROUND, SKY, n.y * 0.5 + 0.5);
    float spec = pow(max(dot(n, normalize(l + v)), 0.0), 32.0) * 0.25;
    vec3 c = base * (ambient + 0.75 * diffuse) + vec3(spec);
    frag_color = vec4(c, u_color.a);
}
