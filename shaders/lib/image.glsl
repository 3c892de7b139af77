// The image being rendered: its size in pixels and the background behind the volume
// (CONTRACT §5).
uniform vec2 uImageSize;   // W, H in pixels
uniform vec3 uBackground;  // linear RGB
