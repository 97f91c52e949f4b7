#pragma once
// How the skeleton's predicates are decided: exactly, or (to measure what exactness buys) in double
// from rounded coordinates. Constructions stay exact in both, so inexact results are compared with
// exact ones, and checked by the exact checker, element by element.

namespace penumbra {

/// Exact (the default), or inexact: for the node finder and the arcs, every sign of the line
/// trace (faces hit, contacts, tangency, landing, order along the line); for the point views, plane
/// sides, piercing, angular order, hit parameters and the order of hits.
enum class Predicates { exact, inexact };

} // namespace penumbra
