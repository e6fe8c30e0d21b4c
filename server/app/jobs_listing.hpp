#pragma once
// GET /api/jobs?offset=&limit=: the job history, newest first, each job with a one-line summary of its setup;
// ?job=ID: that job's entry alone.
#include <memory>

#include "server/app/api_routes.hpp"

namespace nnm::app {

void add_jobs_listing_route(http::Router& router, std::shared_ptr<const ApiContext> context);

}  // namespace nnm::app
