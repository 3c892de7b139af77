// Front-to-back compositing with early termination (SPEC §2):
//   C += T * C_i,  T *= 1 - alpha_i;  stop when T < epsilon.
// The pixel is L = C + T * background, alpha = 1 - T.
uniform float uTermination;  // epsilon
uniform vec3 uBackground;

struct Accumulator {
  vec3 radiance;        // C
  float transmittance;  // T
};

Accumulator beginComposite() { return Accumulator(vec3(0.0), 1.0); }

void composite(inout Accumulator acc, vec4 premultiplied) {
  acc.radiance += acc.transmittance * premultiplied.rgb;
  acc.transmittance *= 1.0 - premultiplied.a;
}

bool terminated(Accumulator acc) {
#if EARLY_TERMINATION
  return acc.transmittance < uTermination;
#else
  return false;
#endif
}

vec4 endComposite(Accumulator acc) {
  return vec4(acc.radiance + acc.transmittance * uBackground, 1.0 - acc.transmittance);
}
