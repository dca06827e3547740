#pragma once
// Clamped uniform B-spline basis on [0, duration] (The NURBS Book, algorithms A2.1-A2.3).
#include <Eigen/Core>
#include <vector>

namespace mavrisk::planning {

class BSplineBasis {
public:
    static constexpr int kMaxDegree = 15;  // evaluate()'s work arrays hold degree + 1 functions

    // `intervals` uniform knot intervals, end knots repeated degree + 1 times (clamped).
    BSplineBasis(int degree, int intervals, double duration_s);

    int degree() const { return degree_; }
    int intervals() const { return intervals_; }
    int controlCount() const { return intervals_ + degree_; }
    double duration() const { return duration_; }
    double knotSpacing() const { return duration_ / intervals_; }
    double knot(int i) const { return knots_[static_cast<std::size_t>(i)]; }

    // Derivatives 0..maxDerivative of the degree + 1 basis functions that are non-zero at t
    // (t clamped to [0, duration]): ders(r, j) is the r-th derivative of basis function first + j.
    // Returns `first`. Derivatives above the degree are zero.
    int evaluate(double t, int maxDerivative, Eigen::MatrixXd& ders) const;

private:
    int degree_, intervals_;
    double duration_;
    std::vector<double> knots_;
};

}  // namespace mavrisk::planning
