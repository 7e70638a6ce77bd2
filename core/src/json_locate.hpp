#pragma once
// Kept for core's own sources; the header is public (kiosk/ names lines of its scenario files too).
#include "dubravka/core/json_locate.hpp"
