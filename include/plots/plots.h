// The whole public API of plots in one include.
#pragma once

#include "plots/agent.h"
#include "plots/data_files.h"
#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/episode_runner.h"
#include "plots/errors.h"
#include "plots/plan_search.h"
#include "plots/registry.h"
#include "plots/rng.h"
