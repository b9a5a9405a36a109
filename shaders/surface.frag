#version 330 core
// Semi-glossy water: a deep blue body, diffuse key light, a tight specular highlight and a Schlick
// Fresnel term that brightens grazing angles towards a sky colour.
in vec3 vViewPos;
in vec3 vViewNormal;
uniform float uAlpha;  // 1: opaque surface; < 1 over the particles
out vec4 fragColor;
void main() {
    vec3 n = normalize(vViewNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(-vViewPos);
    vec3 L = normalize(vec3(0.35, 0.55, 0.75));
    vec3 H = normalize(L + v);
    float diffuse = max(dot(n, L), 0.0);
    float spec = pow(max(dot(n, H), 0.0), 90.0);
    float fresnel = 0.04 + 0.96 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
    vec3 body = vec3(0.05, 0.30, 0.62) * (0.30 + 0.70 * diffuse);
    vec3 sky = vec3(0.62, 0.74, 0.86);
    vec3 colour = mix(body, sky, 0.55 * fresnel) + vec3(0.9 * spec);
    fragColor = vec4(colour, mix(uAlpha, 1.0, fresnel * 0.5));
}
