#version 450
// The post chain on the HDR image, in one pass: bloom (bright-pass and Gaussian blur, added
// back), exposure, a tone curve, and the sRGB encode (done by the sRGB colour attachment).
layout(set = 0, binding = 0) uniform sampler2D hdr;

#include "abi.glsl"
#include "colour.glsl"

// PostPush: src/abi/records.rs.
layout(push_constant) uniform PostBlock { PostPush post; };

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

// Reinhard et al. 2002, the global operator on luminance: L_d = L / (1 + L), colour scaled with it
// so that hue is kept.
vec3 reinhard(vec3 c) {
    return c * (1.0 / (1.0 + luminance(c)));
}

// Narkowicz's 2015 fit of the ACES filmic curve: a toe, a shoulder and saturation near white.
vec3 filmic(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

// The part of the HDR image brighter than the threshold, blurred with a 9×9 Gaussian (σ = 2
// taps) whose taps are 2 texels apart: a wide glow in one pass, at 81 fetches a pixel.
vec3 bloom() {
    vec2 texel = 2.0 / vec2(textureSize(hdr, 0));
    vec3 sum = vec3(0.0);
    float weights = 0.0;
    for (int j = -4; j <= 4; ++j) {
        for (int i = -4; i <= 4; ++i) {
            float w = exp(-float(i * i + j * j) / 8.0);
            vec3 c = texture(hdr, in_uv + vec2(i, j) * texel).rgb;
            sum += w * max(c - post.threshold, 0.0);
            weights += w;
        }
    }
    return sum / weights;
}

void main() {
    vec3 c = texture(hdr, in_uv).rgb;
    if (post.bloom > 0.0) {
        c += post.bloom * bloom();
    }
    c *= post.exposure;
    if (post.tonemap == 1u) {
        c = reinhard(c);
    } else if (post.tonemap == 2u) {
        c = filmic(c);
    }
    out_color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
