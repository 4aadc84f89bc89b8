# planner: added by its issue.
