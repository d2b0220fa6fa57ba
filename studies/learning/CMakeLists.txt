peglab_study(learning SOURCES src/learning.cpp src/learning_report.cpp
             FIGURES learning_figures.py)
