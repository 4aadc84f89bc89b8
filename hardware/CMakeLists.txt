# hardware: added by its issue.
