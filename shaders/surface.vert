#version 330 core
// The fluid surface mesh (marching cubes): world positions and outward normals.
layout(location = 0) in vec3 aPosition;  // m
layout(location = 1) in vec3 aNormal;
uniform mat4 uView;
uniform mat4 uProj;
out vec3 vViewPos;
out vec3 vViewNormal;
void main() {
    vec4 p = uView * vec4(aPosition, 1.0);
    vViewPos = p.xyz;
    vViewNormal = mat3(uView) * aNormal;  // the view matrix is a rotation + translation
    gl_Position = uProj * p;
}
