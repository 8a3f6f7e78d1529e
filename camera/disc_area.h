// Exact area of the intersection of a disc with an axis-aligned rectangle. Both the image bokeh
// (its cells straddle the rim of the unit disc) and the analytic PSF generator (pixels against the
// circles of a radial bokeh) need it; closed forms keep the bowl's singular rim from being point
// sampled.
#pragma once

namespace sweep {

// Area of {(x, y): x² + y² <= 1, x <= X, y <= Y}: the unit disc's "lower-left" part.
double unit_disc_quadrant_area(double X, double Y);
// Area of the disc of radius `radius` centred at the origin, intersected with [x0,x1] × [y0,y1].
double disc_rect_area(double radius, double x0, double x1, double y0, double y1);

}  // namespace sweep
