#version 330 core
// A quiet vertical gradient, neutral grey so that every colour map reads against it.
in float vY;
uniform vec3 uBottom;
uniform vec3 uTop;
out vec4 fragColor;
void main() { fragColor = vec4(mix(uBottom, uTop, vY), 1.0); }
