#pragma once
//! The parts of the module msp, each adding its functions (python/msp_module.cpp calls them).
#include <pybind11/pybind11.h>

#include <initializer_list>
#include <string>

#include "apps/flow_options.h"

namespace msp::py {

void bind_mesh(pybind11::module_& m);   //!< read_mesh, inspect, repair, flow
void bind_atlas(pybind11::module_& m);  //!< atlas, hyperbolic_atlas, teichmuller
void bind_fit(pybind11::module_& m);    //!< fit and the Fit object

//! The CLI's value checks (CLI::IsMember, PositiveNumber) for keyword arguments.
//! \throw InvalidInput naming the argument, the value and the choices.
void check_member(const char* option, const std::string& value, std::initializer_list<const char*> choices);
void check_positive(const char* option, double value);
//! Checks the values and replaces an old scheme name by its canonical one.
void check_flow_options(cli::FlowCliOptions& o);

}  // namespace msp::py
