#version 330 core
// One 1D pass (uDirection: x, then y) of the depth filter on the water's eye-space depth.
// uMode 0, the narrow-range filter (Truong & Yuksel 2018): Gaussian weights; a sample more than uRange
//   behind the centre's plane is dropped together with its mirror sample (no bleeding of the far layer into
//   the near one, edges stay), a sample more than uRange in front is clamped to the centre - uRange.
// uMode 1, the bilateral filter: Gaussian in distance times Gaussian in depth difference.
// The radius in pixels comes from the particle's size at that depth (uWorldRadius_m at uPixelsAtOne
// pixels per metre at one metre), so the look does not change with the distance or the window size.
in vec2 vUv;
uniform sampler2D uDepth;
uniform vec2 uDirection;     // texel step, uv units
uniform int uMode;
uniform float uWorldRadius_m;
uniform float uPixelsAtOne;
uniform float uRange_m;      // narrow range / the bilateral's depth sigma, metres
uniform int uMaxRadius;      // taps on each side at most
const float kFar = 1e5;
out vec4 fragOut;

void main() {
    float z0 = texture(uDepth, vUv).r;
    if (z0 >= kFar) { fragOut = vec4(z0, 0.0, 0.0, 1.0); return; }
    float radius = clamp(uWorldRadius_m * uPixelsAtOne / z0, 1.0, float(uMaxRadius));
    int taps = int(ceil(radius));
    float sigma = max(radius / 2.0, 0.5);
    // The range is taken about the surface's plane along this pass, its slope from the samples half the
    // radius away on both sides (wide enough to span the sprites' bumps), so a surface seen at a
    // grazing angle is smoothed as much as one seen face on; a sample off that plane by more than the
    // range is another layer. No plane (an edge, another layer there): the centre's depth, as in the paper.
    int m = max(taps / 2, 2);
    float zf = texture(uDepth, vUv + float(m) * uDirection).r, zb = texture(uDepth, vUv - float(m) * uDirection).r;
    float slope = (zf < kFar && zb < kFar) ? (zf - zb) / float(2 * m) : 0.0;
    if (abs(slope) * float(m) > 2.0 * uRange_m) slope = 0.0;
    float sum = z0, wsum = 1.0;
    for (int k = 1; k <= taps; ++k) {
        float w = exp(-0.5 * float(k * k) / (sigma * sigma));
        float a = texture(uDepth, vUv + float(k) * uDirection).r;
        float b = texture(uDepth, vUv - float(k) * uDirection).r;
        float pa = z0 + float(k) * slope, pb = z0 - float(k) * slope;  // the plane's depth there
        if (uMode == 0) {
            if (a > pa + uRange_m || b > pb + uRange_m) continue;  // a far sample and its mirror
            a = max(a, pa - uRange_m) - float(k) * slope;           // clamped, then carried back onto z0's pixel
            b = max(b, pb - uRange_m) + float(k) * slope;
            sum += w * (a + b);
            wsum += 2.0 * w;
        } else {
            if (a < kFar) {
                float wa = w * exp(-0.5 * (a - pa) * (a - pa) / (uRange_m * uRange_m));
                sum += wa * (a - float(k) * slope);
                wsum += wa;
            }
            if (b < kFar) {
                float wb = w * exp(-0.5 * (b - pb) * (b - pb) / (uRange_m * uRange_m));
                sum += wb * (b + float(k) * slope);
                wsum += wb;
            }
        }
    }
    fragOut = vec4(sum / wsum, 0.0, 0.0, 1.0);
}
