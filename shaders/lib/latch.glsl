// Uniforms held in registers. Software GL (llvmpipe) reads a uniform in a fragment shader
// lane by lane, as a masked gather with a bounds check, at every read (it cannot assume that
// the group's first lane is active); a walk that read its uniforms inside the loop paid for
// each of them at every segment: 16 gathers, half the unshaded loop's instructions. So the
// uniforms come in blocks by concern (render/uniforms.hpp), and the file that declares a
// block takes it once per pixel into a register copy, in one line:
//   VolumeUniforms gVolume = latched(uVolume);
// a global initialiser, which GLSL runs at the top of main() in the order of declaration,
// so no entry point lists what to latch. The code a walk runs reads only the copies. The
// block's latched() keeps the compiler from propagating the copy back into its uniform,
// and so into the loop: in a fragment shader it selects on gl_FragCoord.x >= 0, which the
// compiler cannot know to be true (the .frag files define LATCH_BY_FRAG_COORD). Compute
// shaders (run once per volume, TF or light, not per frame) select on true.
#ifdef LATCH_BY_FRAG_COORD
#define LATCH_KEEPS (gl_FragCoord.x >= 0.0)
#else
#define LATCH_KEEPS true
#endif
