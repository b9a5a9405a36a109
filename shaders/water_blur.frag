#version 330 core
// A small separable Gaussian on the thickness (9 taps along uDirection): the sum of sprites reads as
// a continuous sheet.
in vec2 vUv;
uniform sampler2D uSource;
uniform vec2 uDirection;
out vec4 fragOut;
void main() {
    const float w[5] = float[5](0.2270, 0.1946, 0.1216, 0.0541, 0.0162);
    vec4 s = w[0] * texture(uSource, vUv);
    for (int k = 1; k < 5; ++k)
        s += w[k] * (texture(uSource, vUv + float(k) * uDirection) + texture(uSource, vUv - float(k) * uDirection));
    fragOut = s;
}
