// Values of the feature defines. They must equal the C++ enums in core/settings.hpp
// (render/shader_variant.cpp maps them; a unit test checks this file against the enums'
// name tables: CLASSIFY_ + the name in capitals, '-' as '_').
#define CLASSIFY_POST 0
#define CLASSIFY_PRE 1
#define CLASSIFY_PREINTEGRATED 2

#define INTERP_NEAREST 0
#define INTERP_LINEAR 1
#define INTERP_CUBIC 2

#define BLEND_COMPOSITE 0
#define BLEND_MIP 1
#define BLEND_MINIP 2
#define BLEND_AVERAGE 3
#define BLEND_ISOSURFACE 4

#define SHADING_NONE 0
#define SHADING_BLINN_PHONG 1
#define SHADING_COOK_TORRANCE 2

#define MODEL_EMISSION_ABSORPTION 0
#define MODEL_EMISSION_ONLY 1
#define MODEL_ABSORPTION_ONLY 2
#define MODEL_SINGLE_SCATTERING 3

#define PHASE_ISOTROPIC 0
#define PHASE_HENYEY_GREENSTEIN 1
#define PHASE_SCHLICK 2
#define PHASE_RAYLEIGH 3
#define PHASE_MIXTURE 4
