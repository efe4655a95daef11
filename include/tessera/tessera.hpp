// Tessera's public API in one include (the shading language is separate:
// tessera/shader.hpp, included by shader sources through Highway's
// foreach_target.h).
#pragma once

#include "tessera/device.hpp"
#include "tessera/image.hpp"
#include "tessera/math.hpp"
#include "tessera/program.hpp"
#include "tessera/result.hpp"
#include "tessera/types.hpp"
