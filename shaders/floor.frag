#version 330 core
// The floor under the domain: a neutral grey plate with a 10 cm grid (anti-aliased with fwidth) that
// fades out beyond the domain's footprint, so scale and depth read at a glance.
in vec3 vWorld;
uniform vec2 uMin;   // domain footprint, metres
uniform vec2 uMax;
uniform float uGridStep_m;
out vec4 fragColor;
void main() {
    vec2 g = vWorld.xy / uGridStep_m;
    vec2 w = fwidth(g);
    vec2 d = abs(fract(g - 0.5) - 0.5) / max(w, vec2(1e-6));
    float line = 1.0 - clamp(min(d.x, d.y), 0.0, 1.0);
    vec2 outside = max(max(uMin - vWorld.xy, vWorld.xy - uMax), vec2(0.0));
    float fade = clamp(1.0 - length(outside) / (0.25 * length(uMax - uMin)), 0.0, 1.0);
    vec3 plate = mix(vec3(0.30, 0.30, 0.31), vec3(0.40, 0.40, 0.41), line);
    fragColor = vec4(plate, 0.9 * fade);
}
