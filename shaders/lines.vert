#version 330 core
layout(location = 0) in vec3 aPosition;  // world, metres
uniform mat4 uViewProj;
void main() { gl_Position = uViewProj * vec4(aPosition, 1.0); }
