#version 330 core
// Obstacles and bodies: an opaque warm grey (so they read apart from the blue water), diffuse key
// light with a soft fill and a small highlight; colour tinted per solid (uTint: bodies, dragged).
in vec3 vViewPos;
in vec3 vViewNormal;
uniform vec3 uTint;
out vec4 fragColor;
void main() {
    vec3 n = normalize(vViewNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(-vViewPos);
    vec3 L = normalize(vec3(0.35, 0.55, 0.75));
    vec3 H = normalize(L + v);
    float diffuse = max(dot(n, L), 0.0);
    float fill = 0.5 + 0.5 * n.y;
    float spec = pow(max(dot(n, H), 0.0), 40.0);
    vec3 colour = uTint * (0.22 + 0.62 * diffuse + 0.16 * fill) + vec3(0.18 * spec);
    fragColor = vec4(colour, 1.0);
}
