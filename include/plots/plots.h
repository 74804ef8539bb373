// The whole discrete public API of plots in one include: the core
// interfaces and the agents. Domains (plots/domains/*.h) and the continuous
// part (plots/continuous/continuous.h) are included separately.
#pragma once

#include "plots/agent.h"
#include "plots/agents/baselines.h"
#include "plots/agents/modular.h"
#include "plots/agents/nosketch.h"
#include "plots/agents/oracle.h"
#include "plots/agents/policy_gradient.h"
#include "plots/agents/sketch_hypotheses.h"
#include "plots/data_files.h"
#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/episode_runner.h"
#include "plots/errors.h"
#include "plots/plan_search.h"
#include "plots/registry.h"
#include "plots/rng.h"
