# The constraint mathematics of the paper's section II and appendix. Depends on Eigen and, for
# the user-input error its validation reports (InputError, Problem), the standard-library-only base.
steadyhand_library(constraints PUBLIC Eigen3::Eigen steadyhand::base)
