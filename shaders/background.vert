#version 330 core
// One triangle covering the screen (no vertex buffer: positions from gl_VertexID).
out float vY;
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
    vY = 0.5 * p.y + 0.5;
    gl_Position = vec4(p, 1.0, 1.0);
}
