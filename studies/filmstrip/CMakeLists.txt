peglab_study(filmstrip SOURCES src/filmstrip.cpp src/filmstrip_report.cpp
             FIGURES filmstrip_figures.py DEPENDS peglab::study_learning)
