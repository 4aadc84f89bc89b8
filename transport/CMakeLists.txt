# transport: added by its issue.
