// Glossy reflections (Settings::glossy): the reflectance that glossy.comp and, at half
// resolution, resolve_upsample.comp (LPV_UPSAMPLE_GLOSSY) apply per pixel. Include after
// lpv/frame.glsl.
#ifndef LPV_GLOSSY_GLSL
#define LPV_GLOSSY_GLSL

// The engine's specular weight over roughness: 1 up to 0.8, fading to 0 at 1, where a material
// is Lambert (the direct shading's specular fades out there too).
float lpv_specular_fade(float roughness) {
    return 1.0 - smoothstep(0.8, 1.0, roughness);
}

// What a surface of G-buffer albedo (rgb: base colour, a: metallic), unit normal n and roughness
// reflects of the light arriving along the mirror direction of the view from p: Schlick's Fresnel
// with the grazing reflectance limited by roughness (Lagarde's form; f0 0.04, or a metal's base
// colour), times lpv_specular_fade. Zero facing away from the camera.
vec3 lpv_glossy_reflectance(vec4 albedo, vec3 p, vec3 n, float roughness) {
    float n_dot_v = dot(n, normalize(lpv.camera_position.xyz - p));
    if (n_dot_v <= 0.0) return vec3(0.0);
    vec3 f0 = mix(vec3(0.04), albedo.rgb, albedo.a);
    vec3 f90 = max(vec3(1.0 - roughness), f0);
    float x = 1.0 - n_dot_v, x2 = x * x;
    return (f0 + (f90 - f0) * (x2 * x2 * x)) * lpv_specular_fade(roughness);
}

#endif
