# The constraint mathematics of the paper's section II and appendix. Depends on Eigen only.
steadyhand_library(constraints PUBLIC Eigen3::Eigen)
