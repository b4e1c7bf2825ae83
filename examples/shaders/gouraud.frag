#version 430
// Gouraud shading: the colour the vertices computed, interpolated.
in vec4 varyingColor;
out vec4 fragColor;

void main(void) {
  fragColor = varyingColor;
}
