// The whole public API of the core library (plots::plots) in one include:
// the interfaces, the agents, the registry and its parameters, the runner
// and its report. Domains (plots/domains/*.h) and the continuous module
// (plots/continuous/continuous.h, plots::continuous) are included
// separately.
#pragma once

#include "plots/agent.h"
#include "plots/baselines/tabular.h"
#include "plots/baselines/modular.h"
#include "plots/agents/nosketch.h"
#include "plots/agents/oracle.h"
#include "plots/baselines/policy_gradient.h"
#include "plots/agents/sketch_hypotheses.h"
#include "plots/benchmark.h"
#include "plots/conformance.h"
#include "plots/data_files.h"
#include "plots/demonstration.h"
#include "plots/environment.h"
#include "plots/episode_runner.h"
#include "plots/errors.h"
#include "plots/parameters.h"
#include "plots/plan_file.h"
#include "plots/plan_search.h"
#include "plots/plugin.h"
#include "plots/registry.h"
#include "plots/rng.h"
#include "plots/run_report.h"
#include "plots/version.h"
