#version 330 core
// The marching-cubes surface in the water's passes (the surface mode shaded as water), one program for
// two passes:
// uPass 0, depth: the nearest surface's eye-space depth (metres) and its mesh normal (view space);
// uPass 1, thickness: each crossing's depth, added when the ray leaves the fluid and taken away when it
//   enters (the mesh is closed and its normals point out), so the sum is the path's length inside;
//   a crossing behind the scene counts at the scene's depth (the path ends on the solid). Depths are
//   taken relative to uReference_m, so the half floats of the sum keep millimetres.
in vec3 vViewPos;
in vec3 vViewNormal;

uniform mat4 uProj;
uniform int uPass;
uniform sampler2D uSceneDepth;  // the scene's window-space depth, full resolution
uniform vec2 uTargetSize;
uniform float uReference_m;

layout(location = 0) out vec4 fragOut;
layout(location = 1) out vec4 normalOut;

void main() {
    float scene = texture(uSceneDepth, gl_FragCoord.xy / uTargetSize).r;
    vec3 n = normalize(vViewNormal);
    float d = -vViewPos.z;
    if (uPass == 0) {
        if (gl_FragCoord.z >= scene) discard;
        fragOut = vec4(d, 0.0, 0.0, 1.0);
        normalOut = vec4(dot(n, vViewPos) > 0.0 ? -n : n, 1.0);  // facing the eye
    } else {
        float ndc = 2.0 * scene - 1.0;
        float sceneEye = uProj[3][2] / (ndc + uProj[2][2]);
        float t = min(d, sceneEye) - uReference_m;
        bool entering = dot(n, vViewPos) < 0.0;  // the outward normal faces the eye
        fragOut = vec4(entering ? -t : t, 0.0, 0.0, 1.0);
        normalOut = vec4(0.0);
    }
}
