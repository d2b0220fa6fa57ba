peglab_study(refinement SOURCES src/refinement.cpp src/refinement_report.cpp
             src/refinement_grids.cpp
             FIGURES refinement_figures.py DEPENDS peglab::study_landscape)
