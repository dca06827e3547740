#pragma once
// Independent cross-check of the facet enumeration: a CGAL convex hull of the 2^k corner images
// of the zonotope (Sec. 3.1's construction). Kept in one translation unit (CGAL compiles slowly).
#include <vector>

#include "core/admissible_set.h"

namespace mavrisk {

struct CornerHull {
    int dimension = 0;          // affine dimension of the corner images
    int simplices = 0;          // triangulated boundary simplices (what convhulln reports; docs/paper-errata.md)
    int slivers = 0;            // near-zero-volume simplices dropped before merging
    std::vector<Facet> facets;  // distinct facets after merging coplanar simplices
};

// Hull of the 2^k corners sum_{i in S} g_i of the set's generators; k at most 16. Only for sets
// with interior (dimension 4); otherwise `dimension` tells and no facets are returned.
CornerHull convexHullOfCorners(const AdmissibleSet& set);

// The CGAL version string, for About boxes and reports.
const char* cgalVersion();

}  // namespace mavrisk
