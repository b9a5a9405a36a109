#version 330 core
// Particles as point sprites: each point covers the screen square of a sphere of radius uRadius_m.
layout(location = 0) in vec3 aPosition;  // metres, relative to uOffset (float or half float)
layout(location = 1) in float aScalar;   // the colour quantity, in its own unit

uniform mat4 uView;
uniform mat4 uProj;
uniform vec3 uOffset;
uniform float uRadius_m;
uniform float uPixelsPerUnitAtOne;  // viewport height / (2 tan(fov/2)): pixels of 1 m seen at 1 m
uniform float uMaxPointSize;
uniform vec2 uRange;                // scalar mapped to the colour map's ends

out float vT;
flat out vec3 vCentre;  // sphere centre, view space

void main() {
    vec4 viewPos = uView * vec4(aPosition + uOffset, 1.0);
    vCentre = viewPos.xyz;
    gl_Position = uProj * viewPos;
    float depth = max(-viewPos.z, 1e-4);
    gl_PointSize = clamp(2.0 * uRadius_m * uPixelsPerUnitAtOne / depth, 1.0, uMaxPointSize);
    float span = uRange.y - uRange.x;
    vT = span > 0.0 ? clamp((aScalar - uRange.x) / span, 0.0, 1.0) : 0.5;
}
