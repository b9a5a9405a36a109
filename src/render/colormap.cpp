#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace sph::render {

namespace {

// 33 evenly spaced samples of each map, read from matplotlib 3.6 (Debian's python3-matplotlib):
//   /usr/bin/python3 -c "import matplotlib; m = matplotlib.colormaps['viridis']; print([m(i/32)[:3] for i in range(33)])"
constexpr std::array<glm::vec3, 33> kViridis{{
    {0.2670f, 0.0049f, 0.3294f},
    {0.2770f, 0.0503f, 0.3757f},
    {0.2823f, 0.0950f, 0.4173f},
    {0.2829f, 0.1359f, 0.4534f},
    {0.2788f, 0.1755f, 0.4834f},
    {0.2706f, 0.2141f, 0.5071f},
    {0.2590f, 0.2515f, 0.5247f},
    {0.2450f, 0.2877f, 0.5373f},
    {0.2297f, 0.3224f, 0.5457f},
    {0.2143f, 0.3556f, 0.5512f},
    {0.1994f, 0.3876f, 0.5546f},
    {0.1856f, 0.4186f, 0.5568f},
    {0.1727f, 0.4488f, 0.5579f},
    {0.1607f, 0.4785f, 0.5581f},
    {0.1490f, 0.5081f, 0.5573f},
    {0.1378f, 0.5375f, 0.5549f},
    {0.1276f, 0.5669f, 0.5506f},
    {0.1206f, 0.5964f, 0.5436f},
    {0.1206f, 0.6258f, 0.5335f},
    {0.1323f, 0.6550f, 0.5197f},
    {0.1579f, 0.6838f, 0.5017f},
    {0.1966f, 0.7118f, 0.4792f},
    {0.2461f, 0.7389f, 0.4520f},
    {0.3041f, 0.7647f, 0.4199f},
    {0.3692f, 0.7889f, 0.3829f},
    {0.4401f, 0.8111f, 0.3410f},
    {0.5160f, 0.8312f, 0.2943f},
    {0.5958f, 0.8487f, 0.2433f},
    {0.6785f, 0.8637f, 0.1895f},
    {0.7624f, 0.8764f, 0.1371f},
    {0.8456f, 0.8873f, 0.0997f},
    {0.9261f, 0.8973f, 0.1041f},
    {0.9932f, 0.9062f, 0.1439f}
}};
constexpr std::array<glm::vec3, 33> kCoolWarm{{
    {0.2298f, 0.2987f, 0.7537f},
    {0.2664f, 0.3533f, 0.8016f},
    {0.3042f, 0.4069f, 0.8453f},
    {0.3433f, 0.4594f, 0.8841f},
    {0.3837f, 0.5102f, 0.9178f},
    {0.4252f, 0.5591f, 0.9461f},
    {0.4677f, 0.6056f, 0.9685f},
    {0.5108f, 0.6494f, 0.9851f},
    {0.5543f, 0.6901f, 0.9955f},
    {0.5978f, 0.7273f, 0.9998f},
    {0.6408f, 0.7608f, 0.9978f},
    {0.6831f, 0.7900f, 0.9898f},
    {0.7240f, 0.8149f, 0.9757f},
    {0.7634f, 0.8351f, 0.9557f},
    {0.8006f, 0.8504f, 0.9300f},
    {0.8353f, 0.8605f, 0.8990f},
    {0.8674f, 0.8644f, 0.8626f},
    {0.8995f, 0.8475f, 0.8178f},
    {0.9256f, 0.8255f, 0.7711f},
    {0.9455f, 0.7986f, 0.7231f},
    {0.9595f, 0.7670f, 0.6741f},
    {0.9675f, 0.7308f, 0.6247f},
    {0.9697f, 0.6905f, 0.5751f},
    {0.9660f, 0.6461f, 0.5259f},
    {0.9567f, 0.5980f, 0.4773f},
    {0.9417f, 0.5464f, 0.4297f},
    {0.9214f, 0.4914f, 0.3834f},
    {0.8959f, 0.4331f, 0.3387f},
    {0.8654f, 0.3711f, 0.2958f},
    {0.8302f, 0.3047f, 0.2549f},
    {0.7906f, 0.2314f, 0.2162f},
    {0.7468f, 0.1400f, 0.1800f},
    {0.7057f, 0.0156f, 0.1502f}
}};

}  // namespace

std::string_view colormapName(Colormap m) {
    switch (m) {
        case Colormap::Viridis: return "viridis";
        case Colormap::CoolWarm: return "coolwarm";
    }
    return "?";
}

glm::vec3 sampleColormap(Colormap m, float t) {
    const auto& table = m == Colormap::Viridis ? kViridis : kCoolWarm;
    const float x = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * static_cast<float>(table.size() - 1);
    const auto i = std::min(static_cast<std::size_t>(x), table.size() - 2);
    const float f = x - static_cast<float>(i);
    return table[i] * (1.0f - f) + table[i + 1] * f;
}

}  // namespace sph::render
