// The continuous part of plots in one include: environments with bounded
// real actions and real observations, demonstrations matched within a
// tolerance, the episode runner and its oracle, the COBYLA learners, the
// Box2D arm and its figures.
#pragma once

#include "plots/continuous/arm.h"
#include "plots/continuous/cobyla.h"
#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/continuous/figure.h"
#include "plots/continuous/learner.h"
#include "plots/continuous/runner.h"
