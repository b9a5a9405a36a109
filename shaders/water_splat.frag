#version 330 core
// The water's sphere splats (particles.vert's sprites), one program for two passes:
// uPass 0, depth: the sphere's eye-space depth (metres in front of the eye) into a float target, the
//   nearest sphere winning by the depth test;
// uPass 1, thickness: the chord through the sphere, scaled so that a packed block sums to its
//   physical thickness, added up (additive blending), with the colour quantity weighted by it.
// Both drop what the scene (floor, solids) hides: its depth texture at this pixel.
in float vT;
flat in vec3 vCentre;

uniform mat4 uProj;
uniform float uRadius_m;
uniform int uPass;
uniform float uChordScale;      // spacing^3 / (4/3 pi r^3): a packed block's chords sum to its depth
uniform sampler2D uSceneDepth;  // the scene's window-space depth, full resolution
uniform vec2 uTargetSize;       // this pass's target, pixels

layout(location = 0) out vec4 fragOut;

void main() {
    vec2 c = gl_PointCoord * 2.0 - 1.0;
    c.y = -c.y;
    float r2 = dot(c, c);
    if (r2 > 1.0) discard;
    float nz = sqrt(1.0 - r2);
    vec3 p = vCentre + vec3(c, nz) * uRadius_m;
    vec4 clip = uProj * vec4(p, 1.0);
    float depth = 0.5 * (clip.z / clip.w) + 0.5;
    float scene = texture(uSceneDepth, gl_FragCoord.xy / uTargetSize).r;
    if (uPass == 0) {
        if (depth >= scene) discard;
        gl_FragDepth = depth;
        fragOut = vec4(-p.z, 0.0, 0.0, 1.0);
    } else {
        // the sphere's centre behind the scene: its chord is hidden
        vec4 cc = uProj * vec4(vCentre, 1.0);
        if (0.5 * (cc.z / cc.w) + 0.5 >= scene) discard;
        float chord = 2.0 * uRadius_m * nz * uChordScale;
        fragOut = vec4(chord, chord * vT, 0.0, 1.0);
    }
}
