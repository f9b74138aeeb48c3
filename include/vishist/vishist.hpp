// vishist's public C++ API: visibility histograms, rendering and TF search from a program (docs in README).
#pragma once
#include "vishist/session.hpp"
#include "vishist/types.hpp"

#define VISHIST_VERSION_MAJOR 0
#define VISHIST_VERSION_MINOR 1
#define VISHIST_VERSION_PATCH 0
