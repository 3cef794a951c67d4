#pragma once
// What run.h5 (H5mdWriter) and a shell's saved state share of the H5MD 1.1 layout: the h5md
// metadata with the units module, the box's attributes, the attributes that give each array its
// unit and frame of reference, and the step grid.
//
// Units are the simulation's own, declared as the units module's system
// "reduced": sigma (the sphere diameter), mass (the sphere mass), cycle (one period of the shaker).
// Frames of reference: positions are box-frame (x relative to the moving box, so inside the H5MD
// box [0, L]^3, periodic axes wrapped into [0, L)); velocities are lab-frame (the paper's);
// angular velocities are the same in both. particles/all/box/displacement and box/velocity hold
// the box's X(t) and V(t) at every particle frame: lab x = position x + displacement x.
#include <H5Cpp.h>

#include <string>

namespace shaker::h5md {

inline constexpr const char* time_unit = "cycle";
inline constexpr const char* length_unit = "sigma";
inline constexpr const char* mass_unit = "mass";
inline constexpr const char* velocity_unit = "sigma cycle-1";
inline constexpr const char* angular_velocity_unit = "rad cycle-1";
inline constexpr const char* energy_unit = "mass sigma+2 cycle-2";

// /h5md: version 1.1, author, creator and the units module (version 1.0, system "reduced").
void write_metadata(H5::H5File& file, const std::string& creator, const std::string& creator_version);

// The box group's H5MD attributes: dimension 3 and the boundary of each axis ("periodic" or
// "none": walls are no boundary condition in H5MD's sense).
void write_box_attributes(H5::Group& box, bool periodic_x, bool periodic_yz);

// The units module's `unit` attribute (scalar, variable-length ASCII string).
void set_unit(H5::DataSet& data, const std::string& unit);
// Which frame an array is measured in: "box" or "lab" (an attribute H5MD leaves to the writer).
void set_frame(H5::DataSet& data, const std::string& frame);

// Steps per cycle: step = round(time * steps_per_cycle) in every element, a grid on which every
// sample (k / samples_per_cycle) and every periodic particle frame (j * trajectory_every) falls
// exactly, so that equal steps mean equal times across elements. The engine is event-driven and
// has no time step of its own; a state written off the grid (the end of a failed run, a shell's
// save) gets the nearest step.
long steps_per_cycle(int samples_per_cycle, double trajectory_every);
long step_at(double time, long steps_per_cycle);

}  // namespace shaker::h5md
