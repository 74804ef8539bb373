// The continuous module of plots in one include (link plots::continuous):
// environments with bounded real actions and real observations,
// demonstrations matched within a tolerance, the episode runner and its
// oracle, the module's registry section, the COBYLA agents, the Box2D arm,
// its plan files' replay and the data of its figures.
#pragma once

#include "plots/continuous/agent.h"
#include "plots/continuous/agents/cobyla.h"
#include "plots/continuous/conformance.h"
#include "plots/continuous/demonstration.h"
#include "plots/continuous/environment.h"
#include "plots/continuous/figure.h"
#include "plots/continuous/plan_file.h"
#include "plots/continuous/registry.h"
#include "plots/continuous/runner.h"
#include "plots/domains/arm.h"
