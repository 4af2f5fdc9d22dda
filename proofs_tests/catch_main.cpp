// SPDX-License-Identifier: GPL-3.0-or-later
// The one Catch2 main of every test executable (kept apart: it is slow to compile).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
