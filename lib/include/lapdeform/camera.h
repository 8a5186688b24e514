#pragma once
/// \file camera.h
/// Camera directions as a user names them (`front`, `side`, `top` or `AZ,EL`), and the camera's
/// axes: what the pictures (lapdeform::render), the viewer and a control curve's screen plane
/// (`ScreenPlane`) all look along.

#include <lapdeform/types.h>

#include <string_view>

namespace lapdeform {

/// A camera direction: the camera looks at the scene from azimuth `azimuth` (degrees about +y,
/// from +z towards +x) and elevation `elevation` (degrees above the x–z plane), with +y up on
/// the screen (−z up when looking straight down, +z when looking straight up).
struct View
{
    double azimuth = 0.0;    ///< degrees; default 0: from +z
    double elevation = 0.0;  ///< degrees in [−90, 90]; default 0
};

/// Parses `front` (0,0: from +z), `side` (90,0: from +x), `top` (0,90: from +y) or `AZ,EL`.
/// \throw InvalidInput naming `text` on anything else or an elevation outside [−90, 90].
View parse_view(std::string_view text);

/// The camera's axes for `view`, as the rows of a rotation: row 0 the screen's right, row 1 its
/// up, row 2 the direction from the scene towards the camera (which looks along −row 2). A
/// point p is at screen (row 0 · p, row 1 · p) and depth row 2 · p.
/// \throw InvalidInput when the azimuth is not finite or the elevation is outside [−90, 90]
Mat3 view_rotation(const View& view);

}  // namespace lapdeform
