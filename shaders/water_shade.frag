#version 330 core
// The water's shading over the scene (van der Laan, Green & Sainz 2009; Green 2010): eye-space
// positions from the smoothed depth, normals from the smaller of the forward and backward differences,
// Schlick's Fresnel (F0 = 0.02 for water) between a procedural sky's reflection and the refracted scene
// (its colour texture sampled at an offset by the normal and the thickness), Beer-Lambert absorption
// exp(-k thickness) per colour channel with k from the water's colour and clarity (after `clarity`
// metres, the light left is the colour), light scattered back in the water's own colour where it is
// deep, and the scene's key light as a specular highlight. Where there is no water, nothing (the scene
// is drawn into the target already).
in vec2 vUv;
uniform sampler2D uSceneColour;
uniform sampler2D uSceneDepth;   // window-space depth of the scene
uniform sampler2D uWaterDepth;   // smoothed eye depth, metres (kFar: none)
uniform sampler2D uThickness;    // r: thickness, metres; g: thickness times the colour quantity (0..1)
uniform sampler2D uColormap;  // one row
uniform sampler2D uNormals;      // the mesh's view-space normals (uMeshNormals 1)
uniform int uMeshNormals;
uniform mat4 uProj;
uniform mat3 uViewToWorld;
uniform vec2 uTexel;             // one texel of uWaterDepth, uv units
uniform vec3 uWaterColour;
uniform float uClarity_m;
uniform int uTint;               // 1: tint by the colour quantity
uniform vec3 uLightView;         // the key light's direction, view space
uniform float uRefraction;       // uv offset per unit of normal and metre of thickness
const float kFar = 1e5;
out vec4 fragColor;

vec3 eyePos(vec2 uv, float d) {
    vec2 ndc = uv * 2.0 - 1.0;
    return vec3(ndc.x * d / uProj[0][0], ndc.y * d / uProj[1][1], -d);
}

vec3 sky(vec3 dir) {
    float up = clamp(dir.z, -1.0, 1.0);
    vec3 horizon = vec3(0.62, 0.68, 0.76), zenith = vec3(0.26, 0.42, 0.68), ground = vec3(0.20, 0.20, 0.21);
    vec3 c = up >= 0.0 ? mix(horizon, zenith, pow(up, 0.6)) : mix(horizon, ground, pow(-up, 0.4));
    vec3 sun = normalize(vec3(0.4, 0.5, 0.75));
    return c + vec3(1.0, 0.95, 0.85) * pow(max(dot(dir, sun), 0.0), 400.0) * 2.0;
}

void main() {
    float sceneDepth = texture(uSceneDepth, vUv).r;
    float d = texture(uWaterDepth, vUv).r;
    if (d >= kFar) discard;  // the scene is drawn there already
    vec3 p = eyePos(vUv, d);
    float dr = texture(uWaterDepth, vUv + vec2(uTexel.x, 0.0)).r, dl = texture(uWaterDepth, vUv - vec2(uTexel.x, 0.0)).r;
    float du = texture(uWaterDepth, vUv + vec2(0.0, uTexel.y)).r, dd = texture(uWaterDepth, vUv - vec2(0.0, uTexel.y)).r;
    vec3 ddx = eyePos(vUv + vec2(uTexel.x, 0.0), dr) - p, ddx2 = p - eyePos(vUv - vec2(uTexel.x, 0.0), dl);
    if (dl < kFar && (dr >= kFar || abs(ddx2.z) < abs(ddx.z))) ddx = ddx2;
    vec3 ddy = eyePos(vUv + vec2(0.0, uTexel.y), du) - p, ddy2 = p - eyePos(vUv - vec2(0.0, uTexel.y), dd);
    if (dd < kFar && (du >= kFar || abs(ddy2.z) < abs(ddy.z))) ddy = ddy2;
    vec3 n = uMeshNormals == 1 ? normalize(texture(uNormals, vUv).xyz) : normalize(cross(ddx, ddy));
    vec3 v = normalize(-p);
    if (dot(n, v) < 0.0) n = -n;

    vec2 th = texture(uThickness, vUv).rg;
    float thickness = th.r;
    vec3 colour = uWaterColour;
    if (uTint == 1 && thickness > 1e-6) colour = mix(uWaterColour, texture(uColormap, vec2(clamp(th.g / thickness, 0.0, 1.0), 0.5)).rgb, 0.85);
    vec3 k = -log(clamp(colour, vec3(0.02), vec3(0.98))) / max(uClarity_m, 1e-3);
    vec3 transmit = exp(-k * thickness);

    vec2 offset = n.xy * uRefraction * min(thickness, 0.3);
    vec2 refrUv = vUv - offset;
    // only refract what lies behind the water (a solid in front stays where it is)
    vec3 behind = texture(uSceneColour, refrUv).rgb;
    vec3 body = behind * transmit + colour * 0.6 * (vec3(1.0) - transmit);

    float cosTheta = clamp(dot(n, v), 0.0, 1.0);
    float fresnel = 0.02 + 0.98 * pow(1.0 - cosTheta, 5.0);
    vec3 reflected = sky(uViewToWorld * reflect(-v, n));
    vec3 h = normalize(uLightView + v);
    float spec = pow(max(dot(n, h), 0.0), 120.0);
    vec3 c = mix(body, reflected, fresnel) + vec3(0.9) * spec;

    vec4 clip = uProj * vec4(p, 1.0);
    gl_FragDepth = min(0.5 * (clip.z / clip.w) + 0.5, sceneDepth);
    fragColor = vec4(c, 1.0);
}
