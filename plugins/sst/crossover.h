// The crossover operators of the Steady State Tournament (docs/algorithms.md §5): the set
// the reference back-end (ECF, floating point genotype) offers, written anew.
// Every operator makes one child from two parents and keeps each gene inside
// [lower, upper], gene 0 included (the reference skips gene 0 in some
// operators and lets others leave the bounds; those defects are not copied).
#pragma once

#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cgda/optimizer.h"

namespace cgda::sst {

enum class Crossover {
  one_point,          // genes [0, c) from one parent, [c, D) from the other
  arithmetic,         // whole arithmetic: a p1 + (1 - a) p2, one a for all genes
  discrete,           // each gene from either parent with probability 1/2
  simple_arithmetic,  // genes [0, k) from one parent, the rest arithmetic
  single_arithmetic,  // one gene arithmetic, the others from one parent
  average,            // (p1 + p2) / 2
  flat,               // each gene uniform between the parents' values
  sbx,                // simulated binary crossover (Deb), distribution index eta
  bga,                // Breeder GA line recombination (Muehlenbein)
  local,              // local arithmetic: one a per gene
  blx_alpha,          // uniform in [min - a d, max + a d], d = |p1 - p2|
  blx_alpha_beta,     // BLX extended alpha towards the better parent, beta away
};

// Config names, in enum order: "one_point", "arithmetic", ...
const std::vector<std::string>& crossover_names();
const std::string& to_string(Crossover op);
// Looks up a config name: false when `name` is not one of crossover_names().
bool parse_crossover(const std::string& name, Crossover* op);
std::vector<Crossover> all_crossovers();

struct CrossoverParameters {
  double sbx_eta = 1.0;         // docs/algorithms.md §5: eta = 1
  double blx_alpha = 0.5;       // docs/algorithms.md §5: alpha = 0.5
  double blx_ab_alpha = 0.75;   // BLX-alpha-beta: extension beyond the better parent
  double blx_ab_beta = 0.25;    // ... and beyond the worse one
};

// One child of `better` and `worse` (parents ordered by fitness; only
// BLX-alpha-beta and BGA use the order, the asymmetric positional operators
// pick which parent leads at random). Parents must lie inside `bounds`;
// the child does too.
Eigen::VectorXd crossover(Crossover op, const Eigen::VectorXd& better, const Eigen::VectorXd& worse,
                          const Bounds& bounds, const CrossoverParameters& parameters, std::mt19937_64& rng);

}  // namespace cgda::sst
