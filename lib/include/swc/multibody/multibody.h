// swc/multibody/multibody.h — the whole rigid-body layer in one include (docs/multibody.md).
#pragma once

#include "swc/multibody/centroidal.h"
#include "swc/multibody/coordinates.h"
#include "swc/multibody/crba.h"
#include "swc/multibody/dense.h"
#include "swc/multibody/energy.h"
#include "swc/multibody/forward_dynamics.h"
#include "swc/multibody/jacobian.h"
#include "swc/multibody/kinematics.h"
#include "swc/multibody/rnea.h"
#include "swc/multibody/spatial.h"
#include "swc/multibody/tree.h"
