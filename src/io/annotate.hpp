// Draws a figure's layout (core/figure.hpp) around or over a render: the canvas of the
// figure's size with the margin bands in its background colour (alpha 1), the render at its
// place, the polygons with 4 x 4 coverage samples a pixel, and the texts through
// OpenImageIO's FreeType text (the DejaVu fonts, Debian's fonts-dejavu-core).
#pragma once

#include "core/figure.hpp"
#include "core/image.hpp"

namespace volray {

Image drawFigure(const Image& render, const Figure& figure);

}  // namespace volray
