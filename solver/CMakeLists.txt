# multigrain::solver — added by the SPH core.
