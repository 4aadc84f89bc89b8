# idl: added by its issue.
