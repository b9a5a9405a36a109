#version 330 core
// One triangle covering the viewport (no vertex buffer: positions from gl_VertexID); vUv in [0, 1].
out vec2 vUv;
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
    vUv = 0.5 * p + 0.5;
    gl_Position = vec4(p, 0.0, 1.0);
}
