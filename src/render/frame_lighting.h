// The frame's lighting for an hour and a weather: the main light's direction from the place and
// date (core/sun.h mainLight: sun by day, moon or stand-in by night), its irradiance from the
// weather's colour and intensity times the hand-over dimming, the sky's ambient cube, exposure
// and wetness from the weather curves.
#pragma once

#include "core/sun.h"
#include "core/weather.h"
#include "render/frame.h"

namespace meridian::render {

FrameLighting frameLighting(const GeoLocation& location, double hour, const WeatherState& weather,
                            float exposureScale = 1.0f);
// The same with the main light given (a bake's art-directed light, probes/lights.h lightAtHour).
FrameLighting frameLighting(const MainLight& light, double hour, const WeatherState& weather,
                            float exposureScale = 1.0f);

} // namespace meridian::render
