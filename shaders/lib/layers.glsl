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
// LAYERn_MASKED: 1 where an intensity volume has NaN or infinite voxels (CONTRACT §11);
// LAYERn_BYTE_LABELS: 1 where a label map's entry indices fit a byte (its stencil is RG32UI);
// LAYERn_ON_FIRST_GRID: 1 where its grid is the first volume's texture's (render/gpu_plan.hpp);
// LAYER_MEDIA, LAYER_TINTS: 1 where some layer is a medium, a tint (render/shader_variant.cpp).
#include "lib/latch.glsl"
#include "lib/constants.glsl"
#include "lib/ray.glsl"
#include "lib/shade.glsl"

#define LAYER_INTENSITY 1
#define LAYER_LABELS 2
#define LAYER_TINT 3

// An intensity volume: the value (R32F), or with shading (world grad f, f) per voxel; with
// non-finite voxels (f, 1 where finite) (RG32F), filtered alike (render/layer_upload.cpp).
layout(binding = TEXTURE_UNIT_LAYER_VOLUMES) uniform sampler3D uLayerVolume[MAX_LAYERS];
// A label map: per voxel, the entries (indices into the table) of the 8 voxels of the cell
// whose low corner it is, voxel (dx, dy, dz) at bit w (dx + 2 dy + 4 dz), w = 16 bits each
// (RGBA32UI), or 8 where every index fits a byte (RG32UI: half the memory and the bandwidth
// of a fetch) (render/layer_upload.cpp).
layout(binding = TEXTURE_UNIT_LAYER_LABELS) uniform usampler3D uLayerLabels[MAX_LAYERS];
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

// A layer on the first volume's grid (a segmentation on its CT's, the common case) takes
// that grid's latched uniforms, which the walk holds anyway: software GL keeps every uniform
// a loop reads in registers for the whole loop, and a layer's own transform and dims cost a
// fifth of a frame by their presence alone (docs/performance.md, several volumes).
LayerUniforms onFirstGridIf(LayerUniforms u, const bool onFirstGrid) {
  if (onFirstGrid) {
    u.indexFromWorld = gVolume.indexFromWorld;
    u.worldFromIndexGradient = gVolume.worldFromIndexGradient;
    u.dims = gVolume.dims;
  }
  return u;
}

// The latched copy of layer i (i a constant at every call: the choice folds away).
LayerUniforms layerUniforms(const int i) {
#if LAYERS > 2
  if (i == 2) return onFirstGridIf(gLayer2, LAYER2_ON_FIRST_GRID == 1);
#endif
#if LAYERS > 1
  if (i == 1) return onFirstGridIf(gLayer1, LAYER1_ON_FIRST_GRID == 1);
#endif
#if LAYERS > 0
  return onFirstGridIf(gLayer0, LAYER0_ON_FIRST_GRID == 1);
#else
  return latched(uLayers[0]);  // compiled alone (tests): no layer reads it
#endif
}

// Whether layer i's stencil packs its entries in bytes (i a constant: the choice folds away).
bool byteLabels(const int i) {
#if LAYERS > 2
  if (i == 2) return LAYER2_BYTE_LABELS == 1;
#endif
#if LAYERS > 1
  if (i == 1) return LAYER1_BYTE_LABELS == 1;
#endif
#if LAYERS > 0
  return LAYER0_BYTE_LABELS == 1;
#else
  return false;
#endif
}

struct LayerMedium {
  vec3 color;
  float extinction;  // per mm
};

// The trilinear interpolant of a cell's 8 corner values at f, and its gradient (index
// space): lo holds the corners at dx = 0, hi at dx = 1, each ordered (dy, dz) = 00, 10, 01,
// 11. As the texture unit filters: along x, then y, then z (7 lerps).
vec4 trilinearWithGradient(vec4 lo, vec4 hi, vec3 f) {
  vec4 alongX = mix(lo, hi, f.x), dx = hi - lo;
  vec2 alongY = mix(alongX.xz, alongX.yw, f.y), dxY = mix(dx.xz, dx.yw, f.y);
  vec2 dy = alongX.yw - alongX.xz;
  return vec4(mix(dxY.x, dxY.y, f.z), mix(dy.x, dy.y, f.z), alongY.y - alongY.x,
              mix(alongY.x, alongY.y, f.z));
}

bool insideVoxelBox(vec3 x, vec3 dims) {
  return all(greaterThanEqual(x, vec3(0.0))) && all(lessThanEqual(x, dims - 1.0));
}

// The label map's reconstruction (CONTRACT §12): the entry whose trilinear weights over the
// 8 voxels around x sum highest (ties: the smaller entry, as entries are sorted by value),
// or the nearest voxel's; xyz: the gradient of its trilinear indicator in index space. The
// 8 entries come in one fetch: the texel of the cell's low corner packs them (16 bits:
// voxel (dx, dy, dz) in component dy + 2 dz, its high half where dx = 1; bytes: in component
// dz, byte dx + 2 dy). lo holds the entries at dx = 0, hi at dx = 1, by (dy, dz) = 00, 10,
// 01, 11.
vec4 labelVote(const int i, vec3 x, bool nearest) {
  LayerUniforms u = layerUniforms(i);
  vec3 b = floor(x), f = x - b;
  uvec4 stencil = texelFetch(uLayerLabels[i], clamp(ivec3(b), ivec3(0), ivec3(u.dims) - 1), 0);
  uvec4 lo, hi;
  if (byteLabels(i)) {
    uvec4 halves = stencil.xxyy >> uvec4(0u, 16u, 0u, 16u);
    lo = halves & 0xFFu;
    hi = (halves >> 8) & 0xFFu;
  } else {
    lo = stencil & 0xFFFFu;
    hi = stencil >> 16;
  }
  uint a = lo.x;
  // Inside a region (most samples): one label, its indicator 1, no gradient.
  if (all(equal(lo, uvec4(a))) && all(equal(hi, uvec4(a)))) return vec4(vec3(0.0), float(a));
  if (nearest) {
    ivec3 o = ivec3(greaterThanEqual(f, vec3(0.5)));
    uint label = o.x == 1 ? hi[o.y + 2 * o.z] : lo[o.y + 2 * o.z];
    vec4 ind = trilinearWithGradient(vec4(equal(lo, uvec4(label))), vec4(equal(hi, uvec4(label))), f);
    return vec4(ind.xyz, float(label));
  }
  // Most boundary cells hold two labels, a (the low corner's) and b (the largest other, or
  // the smallest where a is the largest): their indicators sum to 1, so the one at or above
  // 1/2 wins (a tie: the smaller), and b's gradient is a's negated.
  uvec4 most = max(lo, hi), least = min(lo, hi);
  uint largest = max(max(most.x, most.y), max(most.z, most.w));
  uint smallest = min(min(least.x, least.y), min(least.z, least.w));
  uint other = largest != a ? largest : smallest;
  bvec4 isA = equal(lo, uvec4(a)), isAHi = equal(hi, uvec4(a));
  bool two = all(bvec4(uvec4(isA) | uvec4(equal(lo, uvec4(other))))) &&
             all(bvec4(uvec4(isAHi) | uvec4(equal(hi, uvec4(other)))));
  if (two) {
    vec4 ind = trilinearWithGradient(vec4(isA), vec4(isAHi), f);
    bool takeOther = ind.w < 0.5 || (ind.w == 0.5 && other < a);
    return takeOther ? vec4(-ind.xyz, float(other)) : vec4(ind.xyz, float(a));
  }
  // Junctions of three or more labels: each corner's label's indicator, the largest wins
  // (ties: the smaller label). Vector compares and lerps, no arrays: software GL keeps an
  // array indexed in a loop in memory, and a SIMD group pays this path when one of its
  // lanes is at a junction.
  vec4 best = vec4(0.0, 0.0, 0.0, -1.0);
  uint label = a;
  for (int c = 0; c < 8; ++c) {
    uint candidate = c < 4 ? lo[c] : hi[c - 4];
    vec4 ind = trilinearWithGradient(vec4(equal(lo, uvec4(candidate))),
                                     vec4(equal(hi, uvec4(candidate))), f);
    if (ind.w > best.w || (ind.w == best.w && candidate < label)) {
      best = ind;
      label = candidate;
    }
  }
  return vec4(best.xyz, float(label));
}

vec4 labelEntry(const int i, float label) {
  int k = int(label + 0.5);
  return texelFetch(uLayerTable[i], ivec2(k & 255, k >> 8), 0);
}

// A masked intensity layer's value at index point x; false where the sample is invalid:
// it weighs the non-finite voxels by 1/512 or more (CONTRACT §11, as lib/sample.glsl).
bool maskedLayerValue(const int i, vec3 x, out float value) {
  vec2 field = texture(uLayerVolume[i], (x + 0.5) / layerUniforms(i).dims).rg;
  value = field.r;
  return field.g > 1.0 - 1.0 / 512.0;
}

// Its world gradient: central differences of the trilinear field one voxel apart, none
// (zero) where one of the six samples is invalid (CONTRACT §11).
vec3 maskedLayerGradient(const int i, vec3 x) {
  vec3 d;
  for (int a = 0; a < 3; ++a) {
    vec3 e = vec3(a == 0, a == 1, a == 2);
    float ahead, behind;
    if (!maskedLayerValue(i, x + e, ahead) || !maskedLayerValue(i, x - e, behind)) return vec3(0.0);
    d[a] = 0.5 * (ahead - behind);
  }
  return layerUniforms(i).worldFromIndexGradient * d;
}

// Layer i's medium at a world point, shaded (kind, nearest and masked are constants).
LayerMedium layerMedium(const int i, const int kind, const bool nearest, const bool masked,
                        vec3 world, vec3 towardEye) {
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
    float v;
    if (masked) {
      if (!maskedLayerValue(i, x, v)) return LayerMedium(vec3(0.0), 0.0);  // invalid: no medium
    } else {
      // (world grad f, f) with shading, f alone without (one fetch either way).
      vec4 field = texture(uLayerVolume[i], (x + 0.5) / u.dims);
#if SHADING != SHADING_NONE
      v = field.w;
      gradient = field.xyz;
#else
      v = field.r;
#endif
    }
    float coordinate = clamp((v - u.tableLo) / (u.tableHi - u.tableLo), 0.0, 1.0) *
                           (u.tableSize - 1.0) / u.tableSize + 0.5 / u.tableSize;
    entry = texture(uLayerTable[i], vec2(coordinate, 0.5));
#if SHADING != SHADING_NONE
    if (masked && entry.a > 0.0) gradient = maskedLayerGradient(i, x);
#endif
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
  addLayer(media, layerMedium(0, LAYER0_KIND, LAYER0_NEAREST == 1, LAYER0_MASKED == 1, mid,
                                   towardEye), segmentLength);
#endif
#if LAYERS > 1 && LAYER1_KIND != LAYER_TINT
  addLayer(media, layerMedium(1, LAYER1_KIND, LAYER1_NEAREST == 1, LAYER1_MASKED == 1, mid,
                                   towardEye), segmentLength);
#endif
#if LAYERS > 2 && LAYER2_KIND != LAYER_TINT
  addLayer(media, layerMedium(2, LAYER2_KIND, LAYER2_NEAREST == 1, LAYER2_MASKED == 1, mid,
                                   towardEye), segmentLength);
#endif
  if (!(media.a > 0.0)) return segment;  // the first volume's alone
  float tau0 = depthOf(segment.a);
  vec4 mixture = media + vec4(segment.a > 0.0 ? tau0 * segment.rgb / segment.a : vec3(0.0), tau0);
  float alpha = opacityOf(mixture.a);
  return vec4(mixture.rgb / mixture.a * alpha, alpha);
}
