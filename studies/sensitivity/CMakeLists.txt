peglab_study(sensitivity SOURCES src/sensitivity.cpp
             FIGURES sensitivity_figures.py DEPENDS peglab::study_learning)
