// SPDX-License-Identifier: MIT
// The routes by resource, one file each, every one adding its routes to the one table.
#pragma once

#include "http/route_table.hpp"

namespace rollsim::server {

// page.cpp: /api/health, /api/openapi.json (the document of `routes` as a whole) and
// /api/bundled-studies, which the page's form offers.
void add_page_routes(RouteTable& routes, const RouteContext& context);
// studies.cpp: submit, list, one study, its runs, cancel and resume.
void add_study_routes(RouteTable& routes, const RouteContext& context);
// runs.cpp: runs across studies, one run, its history, checkpoints and surface C_p snapshots,
// cancel and requeue.
void add_run_routes(RouteTable& routes, const RouteContext& context);
// outcomes.cpp: the equilibrium outcomes across studies and of a run, and their reclassification.
void add_outcome_routes(RouteTable& routes, const RouteContext& context);
// events.cpp: the event sequence, polled or as Server-Sent Events.
void add_event_routes(RouteTable& routes, const RouteContext& context);
// databases.cpp: the aerodynamic databases, their equilibria, a database run's points.
void add_database_routes(RouteTable& routes, const RouteContext& context);
// worker.cpp: the protocol of rollsim-worker --server (claims, leases, reports, files).
void add_worker_routes(RouteTable& routes, const RouteContext& context);
// admin.cpp: the online backup of the study database.
void add_admin_routes(RouteTable& routes, const RouteContext& context);
// executor.cpp: where the workers run, and the Slurm jobs of --executor slurm.
void add_executor_routes(RouteTable& routes, const RouteContext& context);

}  // namespace rollsim::server
