peglab_study(landscape SOURCES src/landscape.cpp src/landscape_report.cpp
             FIGURES landscape_figures.py)
