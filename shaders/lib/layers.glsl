// The volumes after the first (CONTRACT §12), each sampled in its own index coordinates
// along the one world ray. At a segment's midpoint each layer that is a medium gives its
// extinction kappa_i and colour c_i (an intensity volume through its TF, a label map
// through its labels' table), shaded with its own gradient; the segment of length l of the
// first volume, (C_0, alpha_0), becomes that of the mixture:
//   tau_0 = -ln(1 - alpha_0),  tau_i = kappa_i l,  tau = sum tau_i,
//   alpha = 1 - exp(-tau),     C = alpha sum_i tau_i c_i / tau,
// exact for media constant over the segment (the first volume's own segment keeps its
// classification: its table, pre-integration, ...). A label map in tint mode is no medium:
// it colours the first volume's samples (layerTint). core/layers.hpp is the same in double.
// LAYERS: how many; LAYERn_KIND: LAYER_INTENSITY, LAYER_LABELS or LAYER_TINT;
// LAYERn_NEAREST: 1 where a label map takes the nearest voxel's label instead of the vote;
// LAYER_MEDIA, LAYER_TINTS: 1 where some layer is a medium, a tint (render/shader_variant.cpp).
#include "lib/latch.glsl"
#include "lib/constants.glsl"
#include "lib/ray.glsl"
#include "lib/shade.glsl"

#define LAYER_INTENSITY 1
#define LAYER_LABELS 2
#define LAYER_TINT 3

// Intensity: the value (R32F), or with shading (world grad f, f) per voxel; a label map:
// r, each voxel's label as the index of its entry in the table, g, the same for the cell
// whose low corner the voxel is where its 8 voxels agree, else -1 (render/layer_upload.cpp).
layout(binding = TEXTURE_UNIT_LAYER_VOLUMES) uniform sampler3D uLayerVolume[MAX_LAYERS];
// Intensity: one row of (c, kappa per mm) over [tableLo, tableHi], filtered; a label map:
// (c, kappa) per entry (tint: (c, 1 where visible)), texel k at (k % 256, k / 256).
layout(binding = TEXTURE_UNIT_LAYER_TABLES) uniform sampler2D uLayerTable[MAX_LAYERS];

struct LayerUniforms {         // render/uniforms.hpp
  mat4 indexFromWorld;         // world mm -> the layer's voxel index
  mat3 worldFromIndexGradient; // R * diag(1 / spacing)
  vec3 dims;                   // voxels per axis
  float valueScale;            // value = texel * valueScale + valueOffset
  float valueOffset;
  float tableLo;               // intensity: the table's first and last texel centres
  float tableHi;
  float tableSize;
  float gradientThreshold;     // |grad| at or below it has no direction
};
layout(std140, binding = UNIFORM_BLOCK_LAYERS) uniform LayersBlock { LayerUniforms uLayers[MAX_LAYERS]; };
LayerUniforms latched(LayerUniforms u) {
  return LATCH_KEEPS ? u : LayerUniforms(mat4(0.0), mat3(0.0), vec3(0.0), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
}
#if LAYERS > 0
LayerUniforms gLayer0 = latched(uLayers[0]);
#endif
#if LAYERS > 1
LayerUniforms gLayer1 = latched(uLayers[1]);
#endif
#if LAYERS > 2
LayerUniforms gLayer2 = latched(uLayers[2]);
#endif

// The latched copy of layer i (i a constant at every call: the choice folds away).
LayerUniforms layerUniforms(const int i) {
#if LAYERS > 2
  if (i == 2) return gLayer2;
#endif
#if LAYERS > 1
  if (i == 1) return gLayer1;
#endif
#if LAYERS > 0
  return gLayer0;
#else
  return latched(uLayers[0]);  // compiled alone (tests): no layer reads it
#endif
}

struct LayerMedium {
  vec3 color;
  float extinction;  // per mm
};

bool insideVoxelBox(vec3 x, vec3 dims) {
  return all(greaterThanEqual(x, vec3(0.0))) && all(lessThanEqual(x, dims - 1.0));
}

// The label map's reconstruction (CONTRACT §12): the entry whose trilinear weights over the
// 8 voxels around x sum highest (ties: the smaller entry, as entries are sorted by value),
// or the nearest voxel's; xyz: the gradient of its trilinear indicator in index space.
vec4 labelVote(const int i, vec3 x, bool nearest) {
  LayerUniforms u = layerUniforms(i);
  ivec3 hi = ivec3(u.dims) - 1;
  vec3 b = floor(x), f = x - b;
  ivec3 base = ivec3(b);
  // Inside a region (most samples): its cell's one label, its indicator 1, no gradient.
  float cell = texelFetch(uLayerVolume[i], clamp(base, ivec3(0), hi), 0).g;
  if (cell >= 0.0) return vec4(vec3(0.0), cell);
  float labels[8];
  for (int c = 0; c < 8; ++c)
    labels[c] = texelFetch(uLayerVolume[i], clamp(base + ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1), ivec3(0), hi), 0).r;
  float weights[8];
  vec3 dWeights[8];
  for (int c = 0; c < 8; ++c) {
    vec3 o = vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
    vec3 w = mix(1.0 - f, f, o);
    vec3 dw = 2.0 * o - 1.0;
    weights[c] = w.x * w.y * w.z;
    dWeights[c] = vec3(dw.x * w.y * w.z, w.x * dw.y * w.z, w.x * w.y * dw.z);
  }
  float label;
  if (nearest) {
    label = texelFetch(uLayerVolume[i], clamp(ivec3(floor(x + 0.5)), ivec3(0), hi), 0).r;
  } else {
    float best = -1.0;
    label = labels[0];
    for (int c = 0; c < 8; ++c) {
      float sum = 0.0;
      for (int d = 0; d < 8; ++d) sum += labels[d] == labels[c] ? weights[d] : 0.0;
      if (sum > best || (sum == best && labels[c] < label)) {
        best = sum;
        label = labels[c];
      }
    }
  }
  vec3 gradient = vec3(0.0);
  for (int c = 0; c < 8; ++c) gradient += labels[c] == label ? dWeights[c] : vec3(0.0);
  return vec4(gradient, label);
}

vec4 labelEntry(const int i, float label) {
  int k = int(label + 0.5);
  return texelFetch(uLayerTable[i], ivec2(k & 255, k >> 8), 0);
}

// Layer i's medium at a world point, shaded (kind and nearest are constants).
LayerMedium layerMedium(const int i, const int kind, const bool nearest, vec3 world, vec3 towardEye) {
  LayerUniforms u = layerUniforms(i);
  vec3 x = (u.indexFromWorld * vec4(world, 1.0)).xyz;
  if (!insideVoxelBox(x, u.dims)) return LayerMedium(vec3(0.0), 0.0);
  vec4 entry;
  vec3 gradient = vec3(0.0);
  if (kind == LAYER_LABELS) {
    vec4 vote = labelVote(i, x, nearest);
    entry = labelEntry(i, vote.w);
    gradient = u.worldFromIndexGradient * vote.xyz;
  } else {
    // (world grad f, f) with shading, f alone without (one fetch either way).
    vec4 field = texture(uLayerVolume[i], (x + 0.5) / u.dims);
#if SHADING != SHADING_NONE
    float v = field.w;
    gradient = field.xyz;
#else
    float v = field.r;
#endif
    float coordinate = clamp((v - u.tableLo) / (u.tableHi - u.tableLo), 0.0, 1.0) *
                           (u.tableSize - 1.0) / u.tableSize + 0.5 / u.tableSize;
    entry = texture(uLayerTable[i], vec2(coordinate, 0.5));
  }
#if SHADING != SHADING_NONE
  if (entry.a > 0.0) entry.rgb = shadeWithThreshold(entry.rgb, gradient, towardEye, u.gradientThreshold);
#endif
  return LayerMedium(entry.rgb, entry.a);
}

// The first volume's colour at a world point with the tint layers' labels applied.
vec3 layerTint(const int i, const bool nearest, vec3 world, vec3 color) {
  LayerUniforms u = layerUniforms(i);
  vec3 x = (u.indexFromWorld * vec4(world, 1.0)).xyz;
  if (!insideVoxelBox(x, u.dims)) return color;
  vec4 entry = labelEntry(i, labelVote(i, x, nearest).w);
  return entry.a > 0.5 ? entry.rgb : color;
}

vec3 tinted(vec3 color, vec3 world) {
#if LAYERS > 0 && LAYER0_KIND == LAYER_TINT
  color = layerTint(0, LAYER0_NEAREST == 1, world, color);
#endif
#if LAYERS > 1 && LAYER1_KIND == LAYER_TINT
  color = layerTint(1, LAYER1_NEAREST == 1, world, color);
#endif
#if LAYERS > 2 && LAYER2_KIND == LAYER_TINT
  color = layerTint(2, LAYER2_NEAREST == 1, world, color);
#endif
  return color;
}

// The optical depth of a segment of opacity alpha, and back; series where float loses
// the digits of 1 - alpha (their next terms are below 1e-6 of the sum).
float depthOf(float alpha) {
  return alpha < 1e-3 ? alpha * (1.0 + 0.5 * alpha) : -log(1.0 - min(alpha, 1.0 - 1e-7));
}
float opacityOf(float tau) { return tau < 1e-3 ? tau * (1.0 - 0.5 * tau) : 1.0 - exp(-tau); }

void addLayer(inout vec4 media, LayerMedium m, float segmentLength) {
  float tau = m.extinction * segmentLength;
  media += vec4(tau * m.color, tau);
}

// The first volume's segment (premultiplied (C, alpha), shaded) of length l at world point
// `mid`, mixed with the layers' media there.
vec4 withLayers(vec4 segment, vec3 mid, vec3 towardEye, float segmentLength) {
  vec4 media = vec4(0.0);  // (sum tau_i c_i, sum tau_i) of the layers
#if LAYERS > 0 && LAYER0_KIND != LAYER_TINT
  addLayer(media, layerMedium(0, LAYER0_KIND, LAYER0_NEAREST == 1, mid, towardEye), segmentLength);
#endif
#if LAYERS > 1 && LAYER1_KIND != LAYER_TINT
  addLayer(media, layerMedium(1, LAYER1_KIND, LAYER1_NEAREST == 1, mid, towardEye), segmentLength);
#endif
#if LAYERS > 2 && LAYER2_KIND != LAYER_TINT
  addLayer(media, layerMedium(2, LAYER2_KIND, LAYER2_NEAREST == 1, mid, towardEye), segmentLength);
#endif
  if (!(media.a > 0.0)) return segment;  // the first volume's alone
  float tau0 = depthOf(segment.a);
  vec4 mixture = media + vec4(segment.a > 0.0 ? tau0 * segment.rgb / segment.a : vec3(0.0), tau0);
  float alpha = opacityOf(mixture.a);
  return vec4(mixture.rgb / mixture.a * alpha, alpha);
}
