// Class 3: every number that enters — flag, scene field, header field, environment
// variable — is finite and in its range, or refused naming the flag, field or file; the
// same defect gets the same rule in every format.
#include <cstdint>
#include <limits>

#include "robustness/robustness.hpp"

namespace volray::robustness {

namespace {

const Defect N = Defect::numbers;

// A render of the kit's volume with `flags`, refused naming `name`.
Case flag(const std::string& test, const std::string& flags, const std::string& name) {
  return {test, N, "volray render p.vti --size 16x16 -o out.png " + flags, {name}};
}

// A scene whose `json` (the inside of its object) is refused naming `pointer`.
Case field(const std::string& test, const std::string& json, const std::string& pointer) {
  return {test, N, "volray render s.json -o out.png", {"s.json", pointer}, [json](const Kit& k) {
            k.write("s.json", "{\"volume\": \"p.vti\", " + json + "}");
          }};
}

// An `info` of `file`, a copy of the kit's `from` with `before` replaced by `after`.
Case header(const std::string& test, const std::string& from, const std::string& before,
            const std::string& after, const std::string& name) {
  std::string file = from;
  file[0] = 'h';  // p.vti -> h.vti
  return {test, N, "volray info " + file, {file, name}, [=](const Kit& k) {
            k.write(file, k.read(from));
            k.replace(file, before, after);
          }};
}

std::string lef(float v) {
  return std::string(reinterpret_cast<const char*>(&v), 4);
}

}  // namespace

std::vector<Case> numberCases() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  return {
      // Flags
      flag("AzimuthNan", "--azimuth nan", "--azimuth"),
      flag("AzimuthInfinite", "--azimuth inf", "--azimuth"),
      flag("AzimuthOverflows", "--azimuth 1e400", "--azimuth"),
      flag("ElevationText", "--elevation up", "--elevation"),
      flag("StepNegative", "--step -1", "--step"),
      flag("StepZero", "--step 0", "--step"),
      flag("StepNanVoxels", "--step nanv", "--step"),
      flag("StepTrailingText", "--step 0.5mm", "--step"),
      flag("TerminationOne", "--termination 1", "--termination"),
      flag("TerminationNegative", "--termination -0.1", "--termination"),
      flag("TerminationNan", "--termination nan", "--termination"),
      flag("BackgroundAboveOne", "--background 1.5,0,0", "--background"),
      flag("BackgroundNegative", "--background 0,-0.1,0", "--background"),
      flag("BackgroundTwoNumbers", "--background 1,1", "--background"),
      flag("IsoNan", "--blend isosurface --iso nan", "--iso"),
      flag("IsoInfinite", "--blend isosurface --iso -inf", "--iso"),
      flag("MaxErrorZero", "--max-error 0", "--max-error"),
      flag("MaxErrorAboveOne", "--max-error 2", "--max-error"),
      flag("MaxErrorNan", "--max-error nan", "--max-error"),
      flag("AlbedoAboveOne", "--model single-scattering --albedo 1.5", "--albedo"),
      flag("AlbedoNan", "--model single-scattering --albedo nan", "--albedo"),
      flag("PhaseGOne", "--model single-scattering --phase henyey-greenstein --phase-g 1",
           "--phase-g"),
      flag("LightIntensityNegative", "--model single-scattering --light-intensity -1",
           "--light-intensity"),
      flag("LightDirectionZero", "--model single-scattering --light-direction 0,0,0",
           "--light-direction"),
      flag("ShadowStepZero", "--model single-scattering --shadow-step 0", "--shadow-step"),
      flag("LightVolumeScaleAboveOne",
           "--model single-scattering --shadows light-volume --light-volume-scale 2",
           "--light-volume-scale"),
      flag("PreintegrationTableOne", "--classify preintegrated --preint-size 1", "--preint"),
      flag("PreintegrationTableHuge", "--classify preintegrated --preint-size 100000", "--preint"),
      flag("TfTableZero", "--tf-table-size 0", "--tf-table-size"),
      flag("TfTableHuge", "--tf-table-size 1000000000", "--tf-table-size"),
      // Within the scene's [2, 65536] but past what the context's 1D textures take
      // (GL_MAX_TEXTURE_SIZE: 16384 on llvmpipe): refused with that limit, not a GL error.
      flag("TfTableAboveTheContextsLimit", "--tf-table-size 16385", "GL_MAX_TEXTURE_SIZE"),
      flag("TfTableAtTheScenesLimit", "--tf-table-size 65536", "GL_MAX_TEXTURE_SIZE"),
      flag("CropInverted", "--crop=5,-5,-5,5,-5,5", "--crop"),
      flag("CropNan", "--crop=nan,5,-5,5,-5,5", "--crop"),
      flag("ClipPlaneZeroNormal", "--clip-plane 0,0,0,0,0,0", "--clip-plane"),
      flag("ClipPlaneInfinite", "--clip-plane 0,0,inf,0,0,1", "--clip-plane"),
      {"SizeZero", N, "volray render p.vti -o out.png --size 0x16", {"--size"}},
      {"SizeTwice", N, "volray render p.vti -o out.png --size 16 --size 32", {"--size"}},
      {"SizeNegative", N, "volray render p.vti -o out.png --size 16x-16", {"--size"}},
      {"SizeExponent", N, "volray render p.vti -o out.png --size 1e3x16", {"--size"}},
      flag("ComponentMissing", "--component 3", "component 3"),
      flag("ComponentText", "--component length", "--component"),
      flag("FrameMissing", "--frame 2", "frame 2"),
      flag("RepeatZero", "--repeat 0", "--repeat"),
      {"RawSpacingZero",
       N,
       "volray info v.raw --raw-dims 2,2,2 --raw-type u8 --raw-spacing 0,1,1",
       {"--raw-spacing"},
       [](const Kit& k) { k.write("v.raw", std::string(8, 'a')); }},
      {"RawSpacingNan",
       N,
       "volray info v.raw --raw-dims 2,2,2 --raw-type u8 --raw-spacing nan,1,1",
       {"--raw-spacing"},
       [](const Kit& k) { k.write("v.raw", std::string(8, 'a')); }},
      {"RawDimsNegative",
       N,
       "volray info v.raw --raw-dims 2,-2,2 --raw-type u8",
       {"--raw-dims"},
       [](const Kit& k) { k.write("v.raw", std::string(8, 'a')); }},
      {"RawDimsText",
       N,
       "volray info v.raw --raw-dims 2,two,2 --raw-type u8",
       {"--raw-dims"},
       [](const Kit& k) { k.write("v.raw", std::string(8, 'a')); }},
      {"ReferenceToleranceTooSmall",
       N,
       "volray reference p.vti --size 8x8 -o r.exr --tolerance 1e-12",
       {"--tolerance"}},
      {"ReferenceToleranceNan",
       N,
       "volray reference p.vti --size 8x8 -o r.exr --tolerance nan",
       {"--tolerance"}},
      {"ReferenceThreadsTooMany",
       N,
       "volray reference p.vti --size 8x8 -o r.exr --threads 40000",
       {"--threads"}},
      {"ReferenceThreadsNegative",
       N,
       "volray reference p.vti --size 8x8 -o r.exr --threads -1",
       {"--threads"}},
      {"CompareErrorScaleNan",
       N,
       "volray compare good.png good.png --error-scale nan",
       {"--error-scale"}},
      {"CompareErrorScaleNegative",
       N,
       "volray compare good.png good.png --error-scale -1 --error-image d.png",
       {"--error-scale"}},
      {"TfRangeInverted", N, "volray tf ct-bone -o t2.json --range 1,0", {"--range"}},
      {"TfRangeNan", N, "volray tf ct-bone -o t2.json --range nan,1", {"--range"}},
      {"BatchJobsZero",
       N,
       "volray batch --scene scene.json p.vti --orbit 2 -o 'o{frame}.png' --jobs 0",
       {"--jobs"}},
      {"BatchShardPastItsCount",
       N,
       "volray batch --scene scene.json p.vti --orbit 2 -o 'o{frame}.png' --shard 3/2",
       {"--shard"}},
      {"BatchOrbitNegative",
       N,
       "volray batch --scene scene.json p.vti --orbit -1 -o 'o{frame}.png'",
       {"--orbit"}},
      {"ViewIdleDelayNan", N, "volray view p.vti --idle-delay nan", {"--idle-delay"}},
      {"ViewWindowTooSmall", N, "volray view p.vti --window 10x10", {"--window"}},
      // Scene fields
      field("SceneAzimuthOverflows", R"("camera": {"azimuth": 1e400})", "1e400"),
      // Shading coefficients with no physical meaning (CONTRACT §6: VTK's ranges).
      field("SceneShininessNegative",
            R"("render": {"shading": {"model": "blinn-phong", "shininess": -5}})",
            "/render/shading/shininess"),
      field("SceneShininessHuge",
            R"("render": {"shading": {"model": "blinn-phong", "shininess": 1000}})",
            "/render/shading/shininess"),
      field("SceneAmbientNegative",
            R"("render": {"shading": {"model": "blinn-phong", "ambient": -0.2}})",
            "/render/shading/ambient"),
      field("SceneDiffuseAboveOne",
            R"("render": {"shading": {"model": "blinn-phong", "diffuse": 2}})",
            "/render/shading/diffuse"),
      field("SceneSpecularNegative",
            R"("render": {"shading": {"model": "cook-torrance", "specular": -1}})",
            "/render/shading/specular"),
      field("SceneLightColourNegative",
            R"("render": {"shading": {"model": "blinn-phong", "light_color": [1, -1, 1]}})",
            "/render/shading/light_color"),
      field("SceneWidthFractional", R"("render": {"width": 1.5})", "/render/width"),
      field("SceneWidthHuge", R"("render": {"width": 10000000000})", "/render/width"),
      field("SceneStepText", R"("render": {"step": "nan"})", "/render/step"),
      field("SceneStepNegative", R"("render": {"step": -2})", "/render/step"),
      field("SceneBackgroundAboveOne", R"("render": {"background": [2, 0, 0]})",
            "/render/background"),
      field("SceneTerminationText", R"("render": {"termination": "1e-3"})", "/render/termination"),
      field("SceneOpacityAboveOne",
            R"("transfer_function": {"opacity": [[0, 0], [100, 1.5]], "color": [[0, 1, 1, 1]]})",
            "/transfer_function/opacity"),
      field("SceneOpacityNegative",
            R"("transfer_function": {"opacity": [[0, -0.5], [100, 1]], "color": [[0, 1, 1, 1]]})",
            "/transfer_function/opacity"),
      field("SceneColourAboveOne",
            R"("transfer_function": {"opacity": [[0, 0], [100, 1]], "color": [[0, 2, 1, 1]]})",
            "/transfer_function/color"),
      field("SceneUnitDistanceZero",
            R"("transfer_function": {"opacity": [[0, 0], [100, 1]], "color": [[0, 1, 1, 1]],)"
            R"( "unit_distance": 0})",
            "unit_distance"),
      field("SceneTfPointsOutOfOrder",
            R"("transfer_function": {"opacity": [[100, 0], [0, 1]], "color": [[0, 1, 1, 1]]})",
            "/transfer_function/opacity"),
      field("SceneCameraUpAlongTheView", R"("camera": {"view_up": [0, 0, 0]})", "view_up"),
      // Environment variables
      {"MemoryLimitText",
       N,
       "VOLRAY_MAX_VOLUME_MB=lots volray info p.vti",
       {"VOLRAY_MAX_VOLUME_MB", "lots"}},
      {"MemoryLimitNegative",
       N,
       "VOLRAY_MAX_VOLUME_MB=-5 volray info p.vti",
       {"VOLRAY_MAX_VOLUME_MB"}},
      {"MemoryLimitEmpty", N, "VOLRAY_MAX_VOLUME_MB= volray info p.vti", {"VOLRAY_MAX_VOLUME_MB"}},
      {"MemoryLimitNan", N, "VOLRAY_MAX_VOLUME_MB=nan volray info p.vti", {"VOLRAY_MAX_VOLUME_MB"}},
      {"MemoryLimitInfinite",
       N,
       "VOLRAY_MAX_VOLUME_MB=inf volray info p.vti",
       {"VOLRAY_MAX_VOLUME_MB"}},
      {"MemoryLimitTrailingText",
       N,
       "VOLRAY_MAX_VOLUME_MB=100MB volray info p.vti",
       {"VOLRAY_MAX_VOLUME_MB"}},
      // Header fields, one rule in every format
      header("VtiSpacingNan", "p.vti", "Spacing=\"0.8 0.8 1.5\"", "Spacing=\"nan 0.8 1.5\"",
             "pacing"),
      header("VtiSpacingZero", "p.vti", "Spacing=\"0.8 0.8 1.5\"", "Spacing=\"0 0.8 1.5\"",
             "pacing"),
      header("VtiSpacingNegative", "p.vti", "Spacing=\"0.8 0.8 1.5\"", "Spacing=\"0.8 -0.8 1.5\"",
             "pacing"),
      header("VtiOriginText", "p.vti", "Origin=\"-4.4 -3.6 -5.25\"", "Origin=\"-4.4 abc -5.25\"",
             "rigin"),
      header("VtiDirectionNotOrthonormal", "p.vti", "Direction=\"1 0 0 0 1 0 0 0 1\"",
             "Direction=\"1 0 0 1 0 0 0 0 1\"", "irection"),
      header("VtiDirectionNan", "p.vti", "Direction=\"1 0 0 0 1 0 0 0 1\"",
             "Direction=\"nan 0 0 0 1 0 0 0 1\"", "irection"),
      header("VtiExtentText", "p.vti", "WholeExtent=\"0 11 0 9 0 7\"",
             "WholeExtent=\"0 11 0 nine 0 7\"", "xtent"),
      header("MetaImageSpacingNegative", "p.mha", "ElementSpacing = 0.8", "ElementSpacing = -0.8",
             "pacing"),
      header("MetaImageSpacingNan", "p.mha", "ElementSpacing = 0.8", "ElementSpacing = nan",
             "ElementSpacing"),
      header("MetaImageOffsetInfinite", "p.mha", "Offset = -4.4", "Offset = inf", "Offset"),
      header("LegacyVtkSpacingNan", "p.vtk", "SPACING 0.8 0.8 1.5", "SPACING nan 0.8 1.5",
             "pacing"),
      header("LegacyVtkSpacingZero", "p.vtk", "SPACING 0.8 0.8 1.5", "SPACING 0.8 0 1.5", "pacing"),
      header("LegacyVtkOriginText", "p.vtk", "ORIGIN -4.4 -3.6 -5.25", "ORIGIN -4.4 x -5.25",
             "rigin"),
      {"NiftiPixdimNan",
       N,
       "volray info h.nii",
       {"h.nii", "pixdim"},
       [=](const Kit& k) {
         k.write("h.nii", k.read("p.nii"));
         k.patch("h.nii", 80, lef(nan));
       }},
      {"NiftiPixdimZero",
       N,
       "volray info h.nii",
       {"h.nii", "pixdim"},
       [](const Kit& k) {
         k.write("h.nii", k.read("p.nii"));
         k.patch("h.nii", 84, lef(0));
       }},
      {"NiftiSclSlopeInfinite",
       N,
       "volray info h.nii",
       {"h.nii", "scl_slope"},
       [](const Kit& k) {
         k.write("h.nii", k.read("p.nii"));
         k.patch("h.nii", 112, lef(std::numeric_limits<float>::infinity()));
       }},
      // What must read: an sform of the other handedness than the qform (Debian's JHU
      // atlases) is NIfTI's own rule, sform first; VTK's warning about it is no error.
      {"NiftiSformFlippedAgainstItsQform",
       N,
       "volray info h.nii",
       {},
       [](const Kit& k) {
         k.write("h.nii", k.read("p.nii"));
         std::string one("\x01\x00", 2);
         k.patch("h.nii", 252, one);     // qform_code 1
         k.patch("h.nii", 254, one);     // sform_code 1
         k.patch("h.nii", 76, lef(-1));  // qfac -1: the qform is left-handed
         for (int r = 0; r < 3; ++r)
           for (int c = 0; c < 4; ++c)
             k.patch("h.nii", 280 + 16 * r + 4 * c, lef(r == c ? (r == 2 ? 1.5f : 0.8f) : 0.0f));
       },
       0},
      {"NrrdSpacingsNan",
       N,
       "volray info h.nrrd",
       {"h.nrrd", "spacings"},
       [](const Kit& k) {
         k.write("h.nrrd",
                 "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                 "endian: little\nspacings: nan 1 1\n\n" +
                     std::string(16, '\0'));
       }},
      {"NrrdDimensionText",
       N,
       "volray info h.nrrd",
       {"h.nrrd", "dimension"},
       [](const Kit& k) {
         k.write("h.nrrd",
                 "NRRD0004\ntype: short\ndimension: 3d\nsizes: 2 2 2\nencoding: raw\n"
                 "endian: little\n\n" +
                     std::string(16, '\0'));
       }},
      {"NrrdSpaceOriginInfinite",
       N,
       "volray info h.nrrd",
       {"h.nrrd", "space origin"},
       [](const Kit& k) {
         k.write("h.nrrd",
                 "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                 "endian: little\nspace origin: (0,inf,0)\n\n" +
                     std::string(16, '\0'));
       }},
  };
}

}  // namespace volray::robustness
