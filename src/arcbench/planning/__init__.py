"""Planning in the loop: the official CEM planner, closed-loop episodes, their replay."""
