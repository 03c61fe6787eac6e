"""Clear accumulation (issue 16): remove the pile a pass left shifted onto a hill."""
