#version 330 core
// Sphere impostor: the sprite's pixel becomes a point on the sphere, with its own depth and normal,
// so particles intersect each other and the floor correctly and are lit like balls.
in float vT;
flat in vec3 vCentre;

uniform mat4 uProj;
uniform float uRadius_m;
uniform sampler2D uColormap;  // one row
uniform int uWater;  // 1: plain water colour, 0: colour map, 2: uFlat (highlighted particles)
uniform vec3 uFlat;

out vec4 fragColor;

void main() {
    vec2 c = gl_PointCoord * 2.0 - 1.0;
    c.y = -c.y;  // gl_PointCoord has its origin at the top left
    float r2 = dot(c, c);
    if (r2 > 1.0) discard;
    vec3 n = vec3(c, sqrt(1.0 - r2));
    vec3 p = vCentre + n * uRadius_m;
    vec4 clip = uProj * vec4(p, 1.0);
    gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;

    vec3 base = uWater == 1 ? vec3(0.12, 0.42, 0.85) : uWater == 2 ? uFlat : texture(uColormap, vec2(vT, 0.5)).rgb;
    vec3 L = normalize(vec3(0.35, 0.55, 0.75));  // key light, view space (upper right, behind the viewer)
    vec3 H = normalize(L + vec3(0.0, 0.0, 1.0));
    float diffuse = max(dot(n, L), 0.0);
    float spec = pow(max(dot(n, H), 0.0), 40.0);
    float rim = pow(1.0 - n.z, 3.0);
    vec3 colour = base * (0.28 + 0.72 * diffuse) + vec3(0.28 * spec) + base * 0.15 * rim;
    fragColor = vec4(colour, 1.0);
}
