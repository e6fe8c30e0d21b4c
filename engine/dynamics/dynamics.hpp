#pragma once
// Everything of engine/dynamics: spatial algebra, Data, kinematics, RNEA, CRBA, ABA, Coriolis, energies, derivatives.
#include "engine/dynamics/aba.hpp"
#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/coriolis.hpp"
#include "engine/dynamics/crba.hpp"
#include "engine/dynamics/data.hpp"
#include "engine/dynamics/derivatives.hpp"
#include "engine/dynamics/derivatives_ad.hpp"
#include "engine/dynamics/energy.hpp"
#include "engine/dynamics/kinematics.hpp"
#include "engine/dynamics/rnea.hpp"
#include "engine/dynamics/spatial.hpp"
