// SPDX-License-Identifier: MIT
// The equilibrium outcomes of a run's history (dynamics/equilibrium.hpp) as the rows the study
// database stores, shared by the worker (at a run's end) and the server (re-classification).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "flow/simulation_state.hpp"
#include "store/result_store.hpp"

namespace rollsim::server {

// One row per hold the history reaches and one for the end; its figures count the window's steps
// that used all time.inner_max_cycles (steps_at_inner_max_cycles). When the flow diverged
// (`diverged` holds the solver's message) the end is classified "flow-diverged" instead, a
// numerical result of the case: the rule quotes the message.
std::vector<OutcomeRow> classify_history(const CaseSpec& spec,
                                         const std::vector<flow::StepRecord>& history,
                                         const std::optional<std::string>& diverged);

}  // namespace rollsim::server
