// Tail probabilities of the distributions the residual diagnostics test
// against: chi-square, F, Student t and the standard normal. Built on the
// regularized incomplete gamma and beta functions (series and Lentz continued
// fractions, Numerical Recipes 3rd ed., 6.2 and 6.4), accurate to ~1e-13
// relative and far into the tails (p down to ~1e-300).
#ifndef RADARCAL_CORE_DISTRIBUTIONS_H_
#define RADARCAL_CORE_DISTRIBUTIONS_H_

namespace radarcal {

// P(a, x) = gamma(a, x) / Gamma(a) and Q = 1 - P, for a > 0, x >= 0; NaN
// outside.
double RegularizedGammaP(double a, double x);
double RegularizedGammaQ(double a, double x);

// I_x(a, b) = B(x; a, b) / B(a, b) for a, b > 0, x in [0, 1]; NaN outside.
double RegularizedBeta(double x, double a, double b);

// P(X > x) for X ~ chi-square with `dof` degrees of freedom (dof > 0).
double ChiSquareSurvival(double x, double dof);

// P(X > x) for X ~ F(dof1, dof2); dof2 = +inf (in practice > 1e7) gives
// chi-square(dof1) / dof1.
double FSurvival(double x, double dof1, double dof2);

// P(|T| > |t|) for T ~ Student t with `dof` degrees of freedom.
double StudentTTwoSided(double t, double dof);

// P(Z > z) for Z ~ N(0, 1).
double NormalSurvival(double z);

}  // namespace radarcal

#endif  // RADARCAL_CORE_DISTRIBUTIONS_H_
