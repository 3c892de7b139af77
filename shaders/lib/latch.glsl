// Uniforms held in registers. Software GL (llvmpipe) reads a uniform in a fragment shader
// lane by lane, as a masked gather with a bounds check, at every read (it cannot assume that
// the group's first lane is active); a walk that read its uniforms inside the loop paid for
// each of them at every segment: 16 gathers, half the unshaded loop's instructions. So the
// code a walk runs reads copies (g..., declared under each uniform), which each file's
// latch...() takes once per pixel and every main() calls first. latched() keeps the compiler
// from propagating a copy back into its uniform, and so into the loop: in a fragment shader
// it selects on gl_FragCoord.x >= 0, which the compiler cannot know to be true (the
// .frag files define LATCH_BY_FRAG_COORD). Compute shaders (run once per volume, TF or
// light, not per frame) keep reading the uniforms.
#ifdef LATCH_BY_FRAG_COORD
#define LATCH_KEEPS (gl_FragCoord.x >= 0.0)
#else
#define LATCH_KEEPS true
#endif
float latched(float x) { return LATCH_KEEPS ? x : 0.0; }
int latched(int x) { return LATCH_KEEPS ? x : 0; }
bool latched(bool x) { return LATCH_KEEPS ? x : false; }
vec3 latched(vec3 x) { return LATCH_KEEPS ? x : vec3(0.0); }
vec4 latched(vec4 x) { return LATCH_KEEPS ? x : vec4(0.0); }
mat3 latched(mat3 x) { return LATCH_KEEPS ? x : mat3(0.0); }
mat4 latched(mat4 x) { return LATCH_KEEPS ? x : mat4(0.0); }
