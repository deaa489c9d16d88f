mission: swim_with_dolphins
