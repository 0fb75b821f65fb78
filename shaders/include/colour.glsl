// Colour arithmetic the shaders share, in linear sRGB (src/colour/ is the f64 reference).
#ifndef COLOUR_GLSL
#define COLOUR_GLSL

// Relative luminance Y of linear sRGB, with the notes' Rec. 709 weights (colour::luma's
// REC709_LUMA_WEIGHTS, which round the derived matrix's Y row).
float luminance(vec3 c) {
    return dot(c, vec3(0.2126, 0.7152, 0.0722));
}

// The sRGB transfer function (IEC 61966-2-1; colour::transfer::srgb_encode), clamped to [0, 1],
// for a target that does not encode on write.
vec3 srgb_encode(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

#endif
